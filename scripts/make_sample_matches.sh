#!/usr/bin/env bash
# Regenerates data/sample_matches/: synthetic two-view match sets at the seed's sizes (20, 96, 573 matches,
# 0.5 px noise, fixed seeds) and their true F, with the deterministic generator lmhls_gen_matches.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
[ -x "$build/host/lmhls_gen_matches" ] || "$root/scripts/build.sh" >/dev/null
out="$root/data/sample_matches"
mkdir -p "$out"
for n in 20 96 573; do
  "$build/host/lmhls_gen_matches" --matches "$n" --noise 0.5 --seed "$n" \
    --out "$out/matches_$n.txt" --F-out "$out/F_true_$n.txt"
done
echo "wrote $out"
