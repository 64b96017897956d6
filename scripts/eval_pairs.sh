#!/usr/bin/env bash
# Accuracy of `lmhls refine IMG1 IMG2` (the CLI, default options unless arguments follow `--`) on every
# annotated pair of ../shared/data/pairs*/ and the calibrated fountain pair, against OpenCV's FM_RANSAC,
# FM_LMEDS, USAC_MAGSAC and USAC_ACCURATE (pairs-dev/OPENCV.json and recomputed on our matches) and PoseLib's
# estimate_fundamental on our matches over seeds 0-9 (median and worst); one table with ratios, their
# geometric mean, the count within 1.05x of USAC_MAGSAC and the pairs above 1.25x. PoseLib 2.0.5 comes from
# PyPI (installed here when missing; LMHLS_WITH_POSELIB=0 skips the column, and it is skipped with a message
# when pip cannot install it).
# Data: ../shared/data or $LMHLS_DATA_DIR; skipped with a message when absent (not part of the repository).
#   scripts/eval_pairs.sh [lmhls_eval_pairs options, e.g. --seeds 10] [-- lmhls refine options]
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
peer=()
if [ "${LMHLS_WITH_POSELIB:-1}" = "1" ]; then
  if ! python3 -c 'import poselib' 2>/dev/null; then
    flags=(-q --disable-pip-version-check --root-user-action=ignore)
    python3 -c 'import os, sys, sysconfig; sys.exit(not os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")))' &&
      flags+=(--break-system-packages)
    echo "eval_pairs: pip installing poselib==2.0.5 (the peer column)" >&2
    python3 -m pip install "${flags[@]}" poselib==2.0.5 >&2 || true
  fi
  if python3 -c 'import poselib' 2>/dev/null; then
    peer=(--poselib "$root/scripts/poselib_fundamental.py")
  else
    echo "eval_pairs: PoseLib is not importable by python3: no PoseLib column" >&2
  fi
fi
"$build/host/image/lmhls_eval_pairs" "$data" --lmhls "$build/host/lmhls" "${peer[@]}" "$@"
