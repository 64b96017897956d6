#!/usr/bin/env bash
# Modeled hardware time of one LM iteration with the dense Cholesky kernel as the reduced solve (the shape of
# the seed's Table 1; docs/ba.md, "Modeled hardware time per iteration"), double / float in each cell: runs
# `lmhls ba P --solver sparse --max-iterations 1 --json` (the sparse run has no hardware model of its own, so
# s_solve is the dense kernel's) on banded synthetic problems of 16, 100 and 500 cameras (points = 100 x
# cameras, seed = cameras) and, when present, Ladybug (../shared/data/bal/problem-49-7776-pre.txt).
#   LMHLS_BUILD_DIR   build tree (default build/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
lmhls="$build/host/lmhls"
gen="$build/host/ba/lmhls_gen_bal"
for t in "$lmhls" "$gen"; do
  [ -x "$t" ] || { echo "model_ba_dense: $t not found (cmake --build $build --target lmhls lmhls_gen_bal)" >&2; exit 3; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cols=()
run() {  # name problem
  for p in double float; do
    "$lmhls" ba "$2" --solver sparse --max-iterations 1 --precision "$p" --json --quiet >"$tmp/$1-$p.json"
  done
  cols+=("$1:$tmp/$1")
}
for m in 16 100 500; do
  "$gen" --cameras "$m" --points $((100 * m)) --seed "$m" --out "$tmp/s$m.bal" 2>/dev/null
  run "synthetic $m" "$tmp/s$m.bal"
done
real="$root/../shared/data/bal/problem-49-7776-pre.txt"
if [ -f "$real" ]; then run "Ladybug 49" "$real"; else echo "model_ba_dense: $real absent, Ladybug skipped" >&2; fi
python3 - "${cols[@]}" <<'EOF'
import json, sys
cols = [a.split(':', 1) for a in sys.argv[1:]]
data = [(n, json.load(open(p + '-double.json')), json.load(open(p + '-float.json'))) for n, p in cols]
def row(label, f):
    print('| ' + label + ' | ' + ' | '.join('%s / %s' % (f(d), f(s)) for _, d, s in data) + ' |')
print('| step, ms per iteration at 200 MHz, double / float | ' +
      ' | '.join('%s: %d cams, %d obs' % (n, d['cameras'], d['observations']) for n, d, _ in data) + ' |')
print('|' + '---|' * (len(data) + 1))
order = ['projection_error', 'jacobian', 'u_v_w', 'eps_a_eps_b', 'augment', 'v_inverse', 'y_blocks', 's_tiles',
         'e_rhs', 's_solve', 'back_substitution', 'total']
for s in order:
    row(s, lambda j: '%.3f' % j['hw_model']['per_iteration'][s]['ms'])
e = lambda j: j['hw_model']['s_engine']
k = lambda j: e(j)['kc705_fit']
print('| S-tile pairs / terms | ' + ' | '.join('%d / %d' % (e(d)['pairs'], e(d)['terms']) for _, d, _ in data) + ' |')
row('full-rate engine (1 term/clock): MAC utilisation, DSP48',
    lambda j: '%.3f, %d' % (e(j)['mac_utilisation'], e(j)['dsp_estimate']))
row('KC705-fitting engine: clocks/term, DSP48', lambda j: '%d, %d' % (k(j)['term_ii'], k(j)['dsp_estimate']))
row('KC705-fitting engine: s_tiles ms, MAC utilisation',
    lambda j: '%.3f, %.3f' % (k(j)['cycles'] / 2e5, k(j)['mac_utilisation']))
row('KC705-fitting engine: total ms', lambda j: '%.3f' % (k(j)['iteration_cycles'] / 2e5))
EOF
