// C-simulation testbench of top sba_yblocks_double_o262144 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_yblocks_double_o262144 [GOLDEN_DIR]   (default: data/golden/sba_yblocks_double_o262144); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_yblocks_double_o262144.hpp"
#include "testbench/handoff/y_blocks_handoff.hpp"

namespace cfg = lmhls::tops::sba_yblocks_double_o262144_config;

typedef lmhls::handoff::YBlocksHandoff<double, cfg::kMaxObs, cfg::kMaxPoints, cfg::kObsDepth, cfg::kWDepth,
                                       cfg::kVinvDepth, cfg::kOutDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_yblocks_double_o262144");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_yblocks_double_o262144(bench.n, bench.np, bench.obs_point, bench.w, bench.vinv, bench.y);
  heap.stop();
  return bench.finish(status, heap);
}
