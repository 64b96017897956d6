#!/usr/bin/env bash
# lmhls ba against Ceres Solver on synthetic BAL problems (banded and photo-collection visibility) and, when
# present, the real Ladybug problem ../shared/data/bal/problem-49-7776-pre.txt. Every solver runs in its own
# process (lmhls_ba_vs_ceres --solver X), one after the other on the same file, so peak memory (ru_maxrss)
# is measured the same way for all: Ceres SPARSE_SCHUR (SuiteSparse) and ITERATIVE_SCHUR + SCHUR_JACOBI,
# lmhls --solver sparse (CHOLMOD) and pcg, the same iteration limit and the same thread count for both
# (Ceres's num_threads, lmhls's --threads). Prints one table (columns in docs/ba.md). Environment:
#   LMHLS_BUILD_DIR     build tree (default build/)
#   BENCH_CAMERAS       synthetic sizes (default "500 2000 5000 10000"); points = 100 x cameras
#   BENCH_KINDS         visibility kinds (default "banded collection")
#   BENCH_ITERATIONS    iteration limit (LM steps) for every solver (default 10)
#   BENCH_BIG, BENCH_BIG_ITERATIONS   from BENCH_BIG cameras on (default 5000) the limit is BENCH_BIG_ITERATIONS (3)
#   BENCH_SOLVERS       default "ceres-sparse ceres-iterative lmhls-sparse lmhls-pcg"
#   BENCH_TIMEOUT       seconds one solver may take before it is stopped and reported as "timeout" (600)
#   BENCH_THREADS       thread counts, each a table of its own (default "1 2")
#   BENCH_ONE_CAMERA    1: every problem as taken by one camera (camera 0's f, k1, k2 for all images, shared:
#                       a Ceres parameter block, lmhls's free parameters; lmhls_ba_vs_ceres --one-camera)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
bench="$build/benchmarks/ba/lmhls_ba_vs_ceres"
gen="$build/host/ba/lmhls_gen_bal"
for t in "$bench" "$gen"; do
  if [ ! -x "$t" ]; then
    echo "bench_ba: $t not found (lmhls_ba_vs_ceres is built only when Ceres is installed;" \
         "build: cmake --build $build --target lmhls_ba_vs_ceres lmhls_gen_bal)" >&2
    exit 3
  fi
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
solvers=(${BENCH_SOLVERS:-ceres-sparse ceres-iterative lmhls-sparse lmhls-pcg})
problems=()
for kind in ${BENCH_KINDS:-banded collection}; do
  for m in ${BENCH_CAMERAS:-500 2000 5000 10000}; do
    f="$tmp/$kind-m$m.bal"
    "$gen" --visibility "$kind" --cameras "$m" --points $((100 * m)) --seed "$m" --out "$f" 2>/dev/null
    problems+=("$kind-m$m:$f:$m")
  done
done
real="$root/../shared/data/bal/problem-49-7776-pre.txt"
if [ -f "$real" ]; then
  problems+=("ladybug-49:$real:49")
else
  echo "bench_ba: $real absent, real BAL problem skipped" >&2
fi
one_camera=()
[ "${BENCH_ONE_CAMERA:-0}" = "1" ] && one_camera=(--one-camera)
for threads in ${BENCH_THREADS:-1 2}; do
echo "bench_ba: $(date -u +%FT%TZ) $(uname -m) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)," \
     "iteration limit ${BENCH_ITERATIONS:-10} (${BENCH_BIG_ITERATIONS:-3} from ${BENCH_BIG:-5000} cameras), $threads thread(s)" \
     "${one_camera[@]}" >&2
printf '%-18s %6s %8s | %-15s %5s %6s %13s %9s %8s %9s | %s\n' problem m nnz solver it linear final s/it rss_MB stile_hw status
for entry in "${problems[@]}"; do
  IFS=: read -r name file m <<<"$entry"
  iters=${BENCH_ITERATIONS:-10}
  if [ "$m" -ge "${BENCH_BIG:-5000}" ]; then iters=${BENCH_BIG_ITERATIONS:-3}; fi
  declare -A per_it=() cost=() rss=()
  for s in "${solvers[@]}"; do
    line=$(timeout "${BENCH_TIMEOUT:-600}" "$bench" --solver "$s" --max-iterations "$iters" --threads "$threads" \
      "${one_camera[@]}" "$file" 2>/dev/null || true)
    if [ -z "$line" ]; then
      printf '%-18s %6s %8s | %-15s %s\n' "$name" "$m" - "$s" "timeout or failure"
      continue
    fi
    declare -A kv=()
    for pair in $line; do kv[${pair%%=*}]=${pair#*=}; done
    per_it[$s]=${kv[s_per_it]}
    cost[$s]=${kv[final]}
    rss[$s]=${kv[peak_rss_mb]}
    hw=${kv[stile_hw_ms]}
    [ "${hw:0:1}" = "-" ] && hw=-
    printf '%-18s %6s %8s | %-15s %5s %6s %13.6e %9.4f %8.1f %9s | %s\n' "$name" "$m" "${kv[nnz]}" "$s" \
      "${kv[iterations]}" "${kv[linear]}" "${kv[final]}" "${kv[s_per_it]}" "${kv[peak_rss_mb]}" "$hw" "${kv[status]}"
  done
  # Ratios, same method side by side (CHOLMOD vs SPARSE_SCHUR, PCG vs ITERATIVE_SCHUR: the same LM path,
  # so the same cost when both run the same steps), then lmhls's best s/it against Ceres's best.
  python3 - "$name" "$(declare -p per_it cost rss)" <<'EOF'
import re, sys
name, decl = sys.argv[1], sys.argv[2]
def table(var):
    m = re.search(r'declare -A %s=\(([^)]*)\)' % var, decl)
    return {k: float(v) for k, v in re.findall(r'\[([^\]]+)\]="([^"]*)"', m.group(1))} if m else {}
t, c, r = table('per_it'), table('cost'), table('rss')
def ratio(l, ce):
    if t.get(l, 0) > 0 and t.get(ce, 0) > 0:
        return '%s / %s: s/it %.2f, cost %+.4f %%, memory %.2f' % (
            l, ce, t[l] / t[ce], 100 * (c[l] - c[ce]) / c[ce], r[l] / r[ce])
    return None
parts = [x for x in (ratio('lmhls-sparse', 'ceres-sparse'), ratio('lmhls-pcg', 'ceres-iterative'),
                     ratio('lmhls-matrix-free', 'ceres-iterative')) if x]
ce = {k: v for k, v in t.items() if k.startswith('ceres') and v > 0}
lm = {k: v for k, v in t.items() if k.startswith('lmhls') and v > 0}
if ce and lm:
    bc, bl = min(ce, key=ce.get), min(lm, key=lm.get)
    parts.append('best %s / best %s: s/it %.2f' % (bl, bc, lm[bl] / ce[bc]))
if parts:
    print('%-18s ratios: %s' % (name, '; '.join(parts)))
EOF
  unset per_it cost rss
done
done
