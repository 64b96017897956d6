// C-simulation testbench of top sba_camblocks_float_c4096 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_camblocks_float_c4096 [GOLDEN_DIR]   (default: data/golden/sba_camblocks_float_c4096); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_camblocks_float_c4096.hpp"
#include "testbench/handoff/camera_blocks_handoff.hpp"

namespace cfg = lmhls::tops::sba_camblocks_float_c4096_config;

typedef lmhls::handoff::CameraBlocksHandoff<float, cfg::kMaxCameras, cfg::kMaxObs, cfg::kCountDepth, cfg::kJacDepth,
                                            cfg::kWDepth, cfg::kPtDepth, cfg::kUDepth, cfg::kEpsADepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_camblocks_float_c4096");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_camblocks_float_c4096(bench.m, bench.counts, bench.jac, bench.w, bench.pt, bench.u, bench.eps_a);
  heap.stop();
  return bench.finish(status, heap);
}
