#!/usr/bin/env bash
# Accuracy of `lmhls refine IMG1 IMG2` (default options) on real photos with ground truth, against OpenCV's
# FM_RANSAC, FM_LMEDS, USAC_MAGSAC and USAC_ACCURATE run alone on the same matches; prints one table.
# Data: ../shared/data/pairs (Kusvod2 booksh/castle, fountain-P11) or $LMHLS_PAIRS_DIR; skipped when absent.
# Extra arguments go to lmhls_eval_pairs (e.g. --ransac-threshold 2 to try other settings).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
pairs="${LMHLS_PAIRS_DIR:-$root/../shared/data/pairs}"
if [ ! -d "$pairs" ]; then
  echo "eval_real_pairs: $pairs not found (real pairs are not part of the repository): skipping"
  exit 0
fi
[ -f "$build/build.ninja" ] || [ -f "$build/Makefile" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target lmhls_eval_pairs -j "$(nproc)" >/dev/null
"$build/host/image/lmhls_eval_pairs" "$pairs" "$@"
