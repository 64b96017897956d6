// C-simulation testbench of top sba_erhs_double_c4096 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_erhs_double_c4096 [GOLDEN_DIR]   (default: data/golden/sba_erhs_double_c4096); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_erhs_double_c4096.hpp"
#include "testbench/handoff/e_rhs_handoff.hpp"

namespace cfg = lmhls::tops::sba_erhs_double_c4096_config;

typedef lmhls::handoff::ERhsHandoff<double, cfg::kMaxCameras, cfg::kMaxObs, cfg::kMaxPoints, cfg::kCountDepth,
                                    cfg::kObsDepth, cfg::kYDepth, cfg::kEpsBDepth, cfg::kEpsADepth, cfg::kOutDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_erhs_double_c4096");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_erhs_double_c4096(bench.m, bench.np, bench.counts, bench.obs_point, bench.y, bench.eps_b, bench.eps_a, bench.e);
  heap.stop();
  return bench.finish(status, heap);
}
