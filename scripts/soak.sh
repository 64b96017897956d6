#!/usr/bin/env bash
# Soak runs, on the normal build in build/ (or $LMHLS_BUILD_DIR):
#  1. 10^4 refinements and 100 bundle adjustments in one process through the library API, resident
#     memory and heap in use flat after warm-up (bounds and their reasons in testbench/reliability/soak_main.cpp);
#  2. a `refine --pairs` batch of 1000 lines with --jobs 2, output identical line for line to each pair
#     run alone, in input order (testbench/reliability/batch_order_test.cpp).
#   scripts/soak.sh [REFINEMENTS [ADJUSTMENTS [BATCH_LINES]]]     defaults 10000 100 1000
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
refinements="${1:-10000}" adjustments="${2:-100}" lines="${3:-1000}"
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target lmhls lmhls_soak test_batch_order >/dev/null
echo "soak: $(date -u +%FT%TZ), $(nproc) cores (shared machine: wall times are indicative only)"
echo "== library API: $refinements refinements, $adjustments bundle adjustments, one process"
/usr/bin/env time -f "   wall %e s, peak RSS %M kB" "$build/testbench/reliability/lmhls_soak" "$refinements" "$adjustments"
echo "== refine --pairs: $lines lines, --jobs 2, against each pair alone"
start=$(date +%s)
LMHLS_BATCH_LINES="$lines" "$build/testbench/reliability/test_batch_order" --gtest_brief=1
echo "   wall $(( $(date +%s) - start )) s"
