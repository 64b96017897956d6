#!/usr/bin/env bash
# RFM benchmarks: (1) the modeled hardware table (latency, DSP) of both architectures beside the seed's
# Table 8, (2) C-simulation CPU time per refinement with Google Benchmark (median of repetitions),
# (3) the same refinements solved by Ceres in the same run (when Ceres is installed), (4) PoseLib's
# refine_fundamental against lmhls in one Python process (when the PyPI module poselib is installed;
# scripts/bench_rfm_vs_poselib.py), and (5) the per-stage plot (docs/rfm_stages.png) when matplotlib is
# available. LMHLS_BUILD_DIR selects the build (e.g. one configured with -DLMHLS_NATIVE=ON).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh" >/dev/null
echo "== modeled hardware (200 MHz, Kintex-7 FPU table)"
"$build/benchmarks/rfm/rfm_hw_table" --csv "$build/rfm_stages.csv"
echo
echo "== C-simulation CPU time per refinement (median of 5 repetitions)"
"$build/benchmarks/rfm/bench_rfm_csim" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 2>/dev/null | grep -E "median|Benchmark|---"
if [ -x "$build/benchmarks/rfm/rfm_vs_ceres" ]; then
  echo
  echo "== same refinement solved by Ceres (same data, same objective, same run)"
  "$build/benchmarks/rfm/rfm_vs_ceres" --repetitions 21
else
  echo "Ceres not installed: no Ceres comparison" >&2
fi
echo
echo "== PoseLib refine_fundamental vs lmhls (same process, data, start and objective)"
if python3 -c "import poselib, numpy" 2>/dev/null; then
  cmake --build "$build" --target lmhls_rfm_bench >/dev/null
  python3 "$root/scripts/bench_rfm_vs_poselib.py" "$build/benchmarks/rfm/liblmhls_rfm_bench.so" --reps 201
else
  echo "poselib (PyPI) not installed for python3: no PoseLib comparison (python3 -m pip install poselib)" >&2
fi
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 "$root/scripts/plot_rfm_stages.py" "$build/rfm_stages.csv" "$root/docs/rfm_stages.png"
else
  echo "matplotlib missing (/usr/bin/python3): no plot" >&2
fi
