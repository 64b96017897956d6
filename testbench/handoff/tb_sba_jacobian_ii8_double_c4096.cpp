// C-simulation testbench of top sba_jacobian_ii8_double_c4096 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_jacobian_ii8_double_c4096 [GOLDEN_DIR]   (default: data/golden/sba_jacobian_ii8_double_c4096); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_jacobian_ii8_double_c4096.hpp"
#include "testbench/handoff/jacobian_handoff.hpp"

namespace cfg = lmhls::tops::sba_jacobian_ii8_double_c4096_config;

typedef lmhls::handoff::JacobianHandoff<double, cfg::kMaxCameras, cfg::kMaxObs, cfg::kMaxPoints, cfg::kCountDepth,
                                        cfg::kObsDepth, cfg::kCamDepth, cfg::kPointDepth, cfg::kMeasDepth,
                                        cfg::kJacDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_jacobian_ii8_double_c4096");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_jacobian_ii8_double_c4096(bench.m, bench.np, bench.counts, bench.obs_point, bench.cameras,
                                             bench.points, bench.measured, bench.loss, bench.loss_scale, bench.jac,
                                             bench.cost);
  heap.stop();
  return bench.finish(status, heap);
}
