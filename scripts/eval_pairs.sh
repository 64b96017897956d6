#!/usr/bin/env bash
# Accuracy of `lmhls refine IMG1 IMG2` (the CLI, default options unless arguments follow `--`) on every
# annotated pair of ../shared/data/pairs*/ and the calibrated fountain pair, against OpenCV's FM_RANSAC,
# FM_LMEDS, USAC_MAGSAC and USAC_ACCURATE (pairs-dev/OPENCV.json and recomputed on our matches); one table
# with ratios, their geometric mean, the count within 1.05x of USAC_MAGSAC and the pairs above 1.25x.
# Data: ../shared/data or $LMHLS_DATA_DIR; skipped with a message when absent (not part of the repository).
#   scripts/eval_pairs.sh [lmhls_eval_pairs options] [-- lmhls refine options]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
data="${LMHLS_DATA_DIR:-$root/../shared/data}"
if [ ! -d "$data" ]; then
  echo "eval_pairs: $data not found (real pairs are not part of the repository): skipping"
  exit 0
fi
[ -f "$build/build.ninja" ] || [ -f "$build/Makefile" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target lmhls lmhls_eval_pairs -j "$(nproc)" >/dev/null
"$build/host/image/lmhls_eval_pairs" "$data" --lmhls "$build/host/lmhls" "$@"
