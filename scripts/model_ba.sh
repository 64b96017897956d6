#!/usr/bin/env bash
# Modeled hardware time per LM iteration (200 MHz, the shipped tops on each part) next to the C-simulation's time,
# from `lmhls ba --solver pcg --json` on synthetic problems (banded and collection, points = 100 x cameras,
# seed = cameras) and, when present, Ladybug (../shared/data/bal/problem-49-7776-pre.txt). Prints one
# column per problem: every step's ms (s_solve = the PCG solve at the run's CG iterations per step: the part's
# PCG top where it has one, else the datapath sharing the engine's array, which no top implements), the
# PCG rows (per CG iteration: product / preconditioner / vectors, bandwidth-bound or not; CG iterations per
# step; DSP dedicated and shared), the totals, and the design's use of the part (DSP48, BRAM18K, DDR).
# A step marked (memory) is bound by its bytes, the others by their schedule. Environment:
#   LMHLS_BUILD_DIR   build tree (default build/)
#   MODEL_PROBLEMS    "kind:cameras:iterations ..." (default "banded:500:10 collection:500:10 collection:3000:3
#                     collection:10000:2")
#   MODEL_PRECISION   double (default) or float
#   MODEL_PARTS       the parts priced, one table each: "kc705 u55c" (default; lmhls ba --part)
# `scripts/model_ba.sh --dense` prints instead the iteration with the dense Cholesky kernel as the reduced
# solve (the shape of the seed's Table 1), double / float in each cell, from `lmhls ba P --solver sparse
# --max-iterations 1 --json` (a sparse run has no hardware model of its own, so s_solve is the dense
# kernel's) on banded problems of 16, 100 and 500 cameras and Ladybug.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
lmhls="$build/host/lmhls"
gen="$build/host/ba/lmhls_gen_bal"
for t in "$lmhls" "$gen"; do
  [ -x "$t" ] || { echo "model_ba: $t not found (cmake --build $build --target lmhls lmhls_gen_bal)" >&2; exit 3; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
real="$root/../shared/data/bal/problem-49-7776-pre.txt"
if [ "${1:-}" = "--dense" ]; then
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
if [ -f "$real" ]; then run "Ladybug 49" "$real"; else echo "model_ba: $real absent, Ladybug skipped" >&2; fi
python3 - "${cols[@]}" <<'EOF'
import json, sys
cols = [a.split(':', 1) for a in sys.argv[1:]]
data = [(n, json.load(open(p + '-double.json')), json.load(open(p + '-float.json'))) for n, p in cols]
def row(label, f):
    print('| ' + label + ' | ' + ' | '.join('%s / %s' % (f(d), f(s)) for _, d, s in data) + ' |')
print('| step, ms per iteration at 200 MHz, double / float | ' +
      ' | '.join('%s: %d cams, %d obs' % (n, d['cameras'], d['observations']) for n, d, _ in data) + ' |')
print('|' + '---|' * (len(data) + 1))
order = ['projection_error', 'jacobian', 'camera_blocks', 'point_blocks', 'augment', 'v_inverse', 'y_blocks', 's_tiles',
         'e_rhs', 's_solve', 'back_substitution', 'total']
for s in order:
    row(s, lambda j: '%.3f' % j['hw_model']['per_iteration'][s]['ms'])
e = lambda j: j['hw_model']['s_engine']
k = lambda j: e(j)['part_fit']
print('| S-tile pairs / terms | ' + ' | '.join('%d / %d' % (e(d)['pairs'], e(d)['terms']) for _, d, _ in data) + ' |')
row('full-rate engine (1 term/clock): MAC utilisation, DSP48',
    lambda j: '%.3f, %d' % (e(j)['mac_utilisation'], e(j)['dsp_estimate']))
row('shipped KC705 design: S-tile clocks/term, DSP48 (with the linearisation and the other SBA tops)',
    lambda j: '%d, %d (%d)' % (k(j)['term_ii'], k(j)['dsp_estimate'], j['hw_model']['fit']['design_dsp']))
row('shipped KC705 design: s_tiles ms, MAC utilisation',
    lambda j: '%.3f, %.3f' % (k(j)['cycles'] / 2e5, k(j)['mac_utilisation']))
row('shipped KC705 design: total ms', lambda j: '%.3f' % (k(j)['iteration_cycles'] / 2e5))
EOF
  exit 0
fi
[ -f "$real" ] || echo "model_ba: $real absent, Ladybug skipped" >&2
for part in ${MODEL_PARTS:-kc705 u55c}; do
jsons=()
for spec in ${MODEL_PROBLEMS:-banded:500:10 collection:500:10 collection:3000:3 collection:10000:2}; do
  IFS=: read -r kind m iters <<<"$spec"
  f="$tmp/$kind-m$m.bal"
  [ -f "$f" ] || "$gen" --visibility "$kind" --cameras "$m" --points $((100 * m)) --seed "$m" --out "$f" 2>/dev/null
  "$lmhls" ba "$f" --solver pcg --max-iterations "$iters" --precision "${MODEL_PRECISION:-double}" --part "$part" \
    --json --quiet >"$tmp/$kind-m$m-$part.json"
  jsons+=("$kind-m$m ($iters it):$tmp/$kind-m$m-$part.json")
done
if [ -f "$real" ]; then
  "$lmhls" ba "$real" --solver pcg --max-iterations 10 --precision "${MODEL_PRECISION:-double}" --part "$part" \
    --json --quiet >"$tmp/ladybug-$part.json"
  jsons+=("ladybug-49 (10 it):$tmp/ladybug-$part.json")
fi
python3 - "${MODEL_PRECISION:-double}" "${jsons[@]}" <<'EOF'
import json, sys
prec, cols = sys.argv[1], [a.split(':', 1) for a in sys.argv[2:]]
data = [(name, json.load(open(path))) for name, path in cols]
part = data[0][1]['hw_model']['fit']
print('\n%s (%s), --part %s:\n' % (part['part'], data[0][1]['hw_model']['memory']['part'], part['board']))
budget = part['dsp_budget']
def row(label, cells):
    print('| ' + label + ' | ' + ' | '.join(cells) + ' |')
row('ms per iteration at 200 MHz, ' + prec, ['%s: %d cams, %d obs' % (n, j['cameras'], j['observations']) for n, j in data])
print('|' + '---|' * (len(data) + 1))
order = ['projection_error', 'jacobian', 'camera_blocks', 'point_blocks', 'augment', 'v_inverse', 'y_blocks', 's_tiles',
         'e_rhs', 's_solve', 'back_substitution']
have = data[0][1]['hw_model']['per_iteration']
steps = [k for k in order if k in have] + sorted(k for k in have if k not in order and k != 'total')
def step_cell(j, s):  # ms, and "(memory)" where the step's bytes, not its schedule, set its time
    c = j['hw_model']['per_iteration'][s]
    return '%.3f%s' % (c['ms'], ' (memory)' if c['bound'] == 'bandwidth' else '')
for s in steps:
    row(s, [step_cell(j, s) for _, j in data])
row('total (full-rate S-tile engine, linearisation at the memory\'s pace)',
    ['%.3f' % j['hw_model']['per_iteration']['total']['ms'] for _, j in data])
ke = lambda j: j['hw_model']['s_engine']['part_fit']
kj = lambda j: j['hw_model']['jacobian']['part_fit']
row('total, the shipped design on the part (linearisation II, S-tile clocks/term)',
    ['%.3f (%d, %d)' % (ke(j)['iteration_cycles'] / 2e5, kj(j)['ii'], ke(j)['term_ii']) for _, j in data])
row('of which jacobian / s_tiles, the shipped design', ['%.3f / %.3f' % (kj(j)['cycles'] / 2e5, ke(j)['cycles'] / 2e5)
                                                        for _, j in data])
# Issue 20's goals per part and problem (ms per iteration of the shipped design, double): the ratio printed.
goals = {('kc705', 'banded-m500'): 50, ('kc705', 'collection-m3000'): 250, ('u55c', 'collection-m3000'): 25}
def goal(n, j):
    g = goals.get((part['board'], n.split(' ')[0])) if prec == 'double' else None
    if g is None:
        return '-'
    ms = ke(j)['iteration_cycles'] / 2e5
    return '%.0f ms: %.1fx (%s)' % (g, ms / g, 'met' if ms <= g and j['hw_model']['fit']['fits'] else 'not met')
row('goal of issue 20 (shipped design, double): the goal, and the total over it', [goal(n, j) for n, j in data])
p = lambda j: j['hw_model']['s_solve_model']
row('PCG: CG iterations per step (this run)', ['%.1f' % p(j)['cg_iterations_per_step'] for _, j in data])
def phase(j, k):
    r = p(j)['pcg']['per_cg_iteration'][k]
    return '%.3f%s' % (r['cycles'] / 2e5, ' (memory)' if r['bandwidth_bound'] else '')
for k in ('product', 'precondition', 'vectors'):
    row('PCG: ' + k + ' ms per CG iteration', [phase(j, k) for _, j in data])
row('PCG: ms per CG iteration', ['%.3f' % p(j)['pcg']['per_cg_iteration']['ms'] for _, j in data])
row('PCG: priced as', ['%s%s' % (p(j)['pcg']['priced_as'], ' (%s)' % p(j)['pcg']['top']
                                  if p(j)['pcg']['priced_as'].startswith('the shipped top') else '') for _, j in data])
row('PCG: S / blocks / vectors on chip, BRAM18 / URAM', ['%s / %s / %s, %d / %d' % tuple(
    ['yes' if p(j)['pcg'][k] else 'no' for k in ('s_on_chip', 'blocks_on_chip', 'vectors_on_chip')] +
    [p(j)['pcg']['bram18k'], p(j)['pcg']['uram']]) for _, j in data])
fit = lambda j: j['hw_model']['fit']
def dsp_cell(j):
    q = p(j)['pcg']
    head = '%d + %d + %d' % (ke(j)['dsp_estimate'], kj(j)['dsp_estimate'], fit(j)['tops_beside_engine_dsp'])
    fits_part = 'fits' if fit(j)['design_dsp'] <= budget else 'does not fit'
    if q['priced_as'].startswith('the shipped top'):  # the part's PCG top, in the design's DSP48
        return '%s + %d (the PCG top; %s %d)' % (head, q['top_dsp'], fits_part, budget)
    if q['top']:  # the part has a PCG top, but this problem is over its maxima
        return '%s + %d (the PCG top, which this problem exceeds; %s %d)' % (head, q['top_dsp'], fits_part, budget)
    return '%s + 0 (no top: a datapath sharing the engine\'s array; a dedicated row unit, %d, %s %d)' % (
        head, q['dsp_dedicated'], 'would fit' if q['part_fit_dedicated'] else 'would not fit', budget)
row('DSP48: engine + linearisation (shipped) + other SBA tops + reduced solve', [dsp_cell(j) for _, j in data])
row('C-simulation s per iteration (this machine)', ['%.3f' % j['time_per_iteration_s'] for _, j in data])
def fits(j):
    f = j['hw_model']['fit']
    why = f['s_tile_calls_problem'] or ('over in ' + ', '.join(f['steps_over_bram18k_budget'])
                                        if f['steps_over_bram18k_budget'] else '')
    return '%s: %d DSP48, %d BRAM18K, %d URAM%s' % ('fits' if f['fits'] else 'does NOT fit', f['design_dsp'],
                                                   f['bram18k_design'], f['uram_design'], ' (' + why + ')' if why else '')
row('hw_model.fit on the part (%d DSP48, %d BRAM18K, %d URAM): DSP48 of the shipped tops, BRAM18K of every step, URAM of the PCG top'
    % (budget, part['bram18k_budget'], part['uram_budget']), [fits(j) for _, j in data])
def external(j):
    f = j['hw_model']['fit']
    kept = ', of which %.0f the records, W and Y kept on the board' % (f['ddr_resident_bytes'] / 1e6) if f['ddr_resident'] else ' (records, W and Y through the host)'
    return '%.0f of %.0f MB%s' % (f['ddr_bytes'] / 1e6, f['ddr_budget_bytes'] / 1e6, kept)
row('external memory the design addresses, of the part\'s', [external(j) for _, j in data])
EOF
done
