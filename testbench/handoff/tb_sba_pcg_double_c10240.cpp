// C-simulation testbench of top sba_pcg_double_c10240 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_pcg_double_c10240 [GOLDEN_DIR]   (default: data/golden/sba_pcg_double_c10240); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_pcg_double_c10240.hpp"
#include "testbench/handoff/pcg_handoff.hpp"

namespace cfg = lmhls::tops::sba_pcg_double_c10240_config;

typedef lmhls::handoff::PcgHandoff<double, cfg::kMaxCameras, cfg::kMaxPairs, cfg::kPairDepth, cfg::kDiagDepth,
                                   cfg::kSDepth, cfg::kEDepth, cfg::kMinvDepth, cfg::kXDepth, cfg::kReportDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_pcg_double_c10240");  // static: the m_axi arrays are hundreds of MiB (a few pages touched)
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_pcg_double_c10240(bench.m, bench.num_pairs, bench.pair_cam, bench.diag_pair, bench.s, bench.e,
                                           bench.tolerance, bench.max_iterations, bench.model_tolerance, bench.minv,
                                           bench.x, bench.report);
  heap.stop();
  return bench.finish(status, heap);
}
