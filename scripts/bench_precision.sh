#!/usr/bin/env bash
# Time to the solution on the KC705 by precision: the modeled iteration of the shipped design (hw_model,
# `lmhls ba --solver pcg --json`, its PCG solve at the run's own CG iterations per step) times the LM steps
# each precision takes to come within 0.01 % of double's cost after N steps on the same problem. A cheaper
# iteration in float is a result only if float gets there, and in as many steps. Problems: synthetic
# (lmhls_gen_bal, points = 100 x cameras, seed = cameras). Environment:
#   LMHLS_BUILD_DIR   build tree (default build/)
#   PRECISION_PROBLEMS "kind:cameras:steps ..." (default "banded:500:20 collection:500:20 collection:3000:20")
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
lmhls="$build/host/lmhls"
gen="$build/host/ba/lmhls_gen_bal"
for t in "$lmhls" "$gen"; do
  [ -x "$t" ] || { echo "bench_precision: $t not found (cmake --build $build --target lmhls lmhls_gen_bal)" >&2; exit 3; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cols=()
for spec in ${PRECISION_PROBLEMS:-banded:500:20 collection:500:20 collection:3000:20}; do
  IFS=: read -r kind m steps <<<"$spec"
  f="$tmp/$kind-m$m.bal"
  "$gen" --visibility "$kind" --cameras "$m" --points $((100 * m)) --seed "$m" --out "$f" 2>/dev/null
  for p in double float; do
    "$lmhls" ba "$f" --solver pcg --max-iterations "$steps" --precision "$p" --json --quiet >"$tmp/$kind-m$m-$p.json"
  done
  cols+=("$kind-m$m:$tmp/$kind-m$m")
done
python3 - "${cols[@]}" <<'PY'
import json, sys
def first_within(costs, target):
    for k, c in enumerate(costs, 1):
        if c <= target:
            return k
    return None
print('| problem | precision | ms per iteration (shipped KC705 design) | cost after the last step | steps to double\'s cost + 0.01 % | modeled time to it, ms |')
print('|---|---|---|---|---|---|')
for arg in sys.argv[1:]:
    name, base = arg.split(':', 1)
    runs = {p: json.load(open('%s-%s.json' % (base, p))) for p in ('double', 'float')}
    target = runs['double']['cost_per_iteration'][-1] * (1 + 1e-4)
    for p in ('double', 'float'):
        j = runs[p]
        ms = j['hw_model']['s_engine']['part_fit']['iteration_cycles'] / (j['hw_model']['clock_mhz'] * 1e3)
        k = first_within(j['cost_per_iteration'], target)
        fits = j['hw_model']['fit']['fits']
        print('| %s (%d cams, %d obs, %d steps) | %s | %.1f%s | %.6g | %s | %s |' % (
            name, j['cameras'], j['observations'], len(j['cost_per_iteration']), p, ms, '' if fits else ' (does NOT fit)',
            j['cost_per_iteration'][-1], k if k else 'not within %d' % len(j['cost_per_iteration']),
            '%.0f' % (k * ms) if k else '-'))
PY
