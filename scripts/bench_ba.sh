#!/usr/bin/env bash
# lmhls ba against Ceres Solver (DENSE_SCHUR and SPARSE_SCHUR, one thread, same iteration limit) on
# synthetic BAL problems of 16..500 cameras and, when present, on the real Ladybug problem
# ../shared/data/bal/problem-49-7776-pre.txt. Prints one table (see docs/ba.md for the columns).
#   LMHLS_BUILD_DIR     build tree (default build/)
#   BENCH_CAMERAS       synthetic sizes (default "16 49 100 250 500"); points = 100 x cameras
#   BENCH_ITERATIONS    iteration limit for every solver (default 20)
#   BENCH_DENSE_MAX     largest camera count run with the dense solvers (default 500)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
bench="$build/benchmarks/ba/lmhls_ba_vs_ceres"
gen="$build/host/ba/lmhls_gen_bal"
for t in "$bench" "$gen"; do
  if [ ! -x "$t" ]; then
    echo "bench_ba: $t not found (lmhls_ba_vs_ceres is built only when Ceres and Google Benchmark are installed;" \
         "build: cmake --build $build --target lmhls_ba_vs_ceres lmhls_gen_bal)" >&2
    exit 3
  fi
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
files=()
for m in ${BENCH_CAMERAS:-16 49 100 250 500}; do
  "$gen" --cameras "$m" --points $((100 * m)) --seed "$m" --out "$tmp/synthetic-m$m.bal" 2>/dev/null
  files+=("$tmp/synthetic-m$m.bal")
done
real="$root/../shared/data/bal/problem-49-7776-pre.txt"
if [ -f "$real" ]; then
  files+=("$real")
else
  echo "bench_ba: $real absent, real BAL problem skipped" >&2
fi
echo "bench_ba: $(date -u +%FT%TZ) $(uname -m), iteration limit ${BENCH_ITERATIONS:-20}, one thread" >&2
exec "$bench" --max-iterations "${BENCH_ITERATIONS:-20}" --dense-max-cameras "${BENCH_DENSE_MAX:-500}" "${files[@]}"
