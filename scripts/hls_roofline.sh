#!/usr/bin/env bash
# Roofline table of one SBA iteration on the KC705 (hls/sba/sba_cycle_model.hpp, hls/fpu/memory_model.hpp):
# per step the modeled cycles, the compute schedule, the memory term (busiest m_axi bundle or DRAM) and
# whether the step is compute- or bandwidth-bound, in double and float; then the S-tile engine's
# KC705-fitting variants. Problems: synthetic BAL problems written by lmhls_gen_bal (points = 100 x cameras,
# seed = cameras), default cameras 16 and 64 (the shipped tops' maximum); pass others as arguments.
#   scripts/hls_roofline.sh [CAMERAS ...]          build dir: $LMHLS_BUILD_DIR or build/
# The numbers in docs/vitis_handoff.md and docs/ba.md ("Roofline") come from this script.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
lmhls="$build/host/lmhls"
gen="$build/host/ba/lmhls_gen_bal"
for tool in "$lmhls" "$gen"; do
  if [ ! -x "$tool" ]; then
    echo "hls_roofline: $tool not found; build it first: cmake --build $build --target lmhls lmhls_gen_bal" >&2
    exit 3
  fi
done
cams=("$@")
[ ${#cams[@]} -gt 0 ] || cams=(16 64)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for m in "${cams[@]}"; do
  "$gen" --cameras "$m" --points $((100 * m)) --seed "$m" --out "$work/p$m.bal" 2>/dev/null
  for prec in double float; do
    "$lmhls" ba "$work/p$m.bal" --max-iterations 1 --json --solver sparse --precision "$prec" \
      >"$work/p$m.$prec.json" 2>/dev/null
  done
done
python3 - "$work" "${cams[@]}" <<'PY'
import json, sys
work, cams = sys.argv[1], sys.argv[2:]
for m in cams:
    d = {p: json.load(open("%s/p%s.%s.json" % (work, m, p))) for p in ("double", "float")}
    h = d["double"]
    print("\n%s cameras, %d points, %d observations; %d S-tile pairs, %d terms\n" % (
        m, h["points"], h["observations"], h["hw_model"]["s_engine"]["pairs"], h["hw_model"]["s_engine"]["terms"]))
    print("| step (double / float) | modeled cycles | compute | memory: max(port, DRAM) | bound | BRAM18K |")
    print("|---|---|---|---|---|---|")
    # Algorithm 1 order (JSON objects come back sorted by name); a renamed solve step goes where s_solve is.
    algo = ["projection_error", "jacobian", "camera_blocks", "point_blocks", "augment", "v_inverse", "y_blocks",
            "s_tiles", "e_rhs", "s_solve", "back_substitution"]
    steps = list(d["double"]["hw_model"]["per_iteration"])
    order = [s for s in algo if s in steps] + [s for s in steps if s not in algo and s != "total"] + ["total"]
    budget = d["double"]["hw_model"]["memory"]["bram18k_budget"]
    for s in order:
        a, b = d["double"]["hw_model"]["per_iteration"][s], d["float"]["hw_model"]["per_iteration"][s]
        mem = lambda x: "-" if s == "total" else str(max(x["port_cycles"], x["dram_cycles"]))
        over = lambda x: " (over %d)" % budget if x["bram18k"] > budget else ""
        print("| %s | %d / %d | %d / %d | %s / %s | %s / %s | %d%s / %d%s |" % (
            s, a["cycles"], b["cycles"], a["compute_cycles"], b["compute_cycles"], mem(a), mem(b),
            a["bound"], b["bound"], a["bram18k"], over(a), b["bram18k"], over(b)))
    for p in ("double", "float"):
        e = d[p]["hw_model"]["s_engine"]
        k = e["part_fit"]
        fit = d[p]["hw_model"]["fit"]
        head = "\n%s: full-rate engine %d DSP48, %d cycles (compute alone %d), MAC utilisation %.3f; " % (
            p, e["dsp_estimate"], e["cycles"], e["compute_cycles"], e["mac_utilisation"])
        if k["term_ii"] == 0:
            print(head + "KC705: no variant of the shipped engine is modeled")
            continue
        j = d[p]["hw_model"]["jacobian"]["part_fit"]
        print(head + "shipped KC705 design: TermII %d, %d DSP48, %d cycles, utilisation %.3f, beside the "
              "linearisation at II %d (%d DSP48, %d cycles): %d DSP48 with the other SBA tops (%s), iteration %d "
              "cycles = %.3f ms; same modeled engine rate down to TermII %d (%d DSP48)" % (
                  k["term_ii"], k["dsp_estimate"], k["cycles"], k["mac_utilisation"], j["ii"], j["dsp_estimate"],
                  j["cycles"], fit["design_dsp"], "fits" if fit["design_dsp"] <= fit["dsp_budget"] else "over",
                  k["iteration_cycles"], k["iteration_cycles"] / (d[p]["hw_model"]["clock_mhz"] * 1e3),
                  k["balanced_term_ii"], k["balanced_dsp_estimate"]))
PY
