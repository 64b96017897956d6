#!/usr/bin/env bash
# Regenerates the golden data of the hand-off testbenches (data/golden/<top>/) for every top listed in
# hls/tops/shipped_tops.txt, with the lmhls_handoff_golden tool (Eigen references, deterministic seeds).
# Usage: scripts/make_handoff_golden.sh [BUILD_DIR]     (default: $LMHLS_BUILD_DIR or ./build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-${LMHLS_BUILD_DIR:-$root/build}}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target lmhls_handoff_golden -j 2
"$build/testbench/handoff/lmhls_handoff_golden" "$root/hls/tops/shipped_tops.txt" "$root/data/golden"
