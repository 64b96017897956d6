#!/usr/bin/env bash
# Writes a synthetic BAL problem with known truth (host/ba/synthetic.hpp) by running the lmhls_gen_bal
# tool of the build tree. Example:
#   scripts/gen_bal.sh --cameras 49 --points 4900 --noise 0.5 --seed 1 --out /tmp/p49.bal [--truth-out t.bal]
# --visibility banded (default, a video sequence) or collection (a photo collection: landmarks, uneven
# popularity, heavy-tailed tracks; up to 10000 cameras / 5M observations). Cameras 2..100000.
# Build dir: $LMHLS_BUILD_DIR or build/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
tool="$build/host/ba/lmhls_gen_bal"
if [ ! -x "$tool" ]; then
  echo "gen_bal: $tool not found; build it first: cmake --build $build --target lmhls_gen_bal" >&2
  exit 3
fi
exec "$tool" "$@"
