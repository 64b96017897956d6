// C-simulation testbench of top sba_ptblocks_float_p4096 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_ptblocks_float_p4096 [GOLDEN_DIR]   (default: data/golden/sba_ptblocks_float_p4096); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_ptblocks_float_p4096.hpp"
#include "testbench/handoff/point_blocks_handoff.hpp"

namespace cfg = lmhls::tops::sba_ptblocks_float_p4096_config;

typedef lmhls::handoff::PointBlocksHandoff<float, cfg::kMaxPoints, cfg::kMaxTerms, cfg::kMaxObs, cfg::kCountDepth,
                                           cfg::kTermDepth, cfg::kPtDepth, cfg::kVDepth, cfg::kEpsBDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_ptblocks_float_p4096");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_ptblocks_float_p4096(bench.n, bench.counts, bench.terms, bench.pt, bench.v, bench.eps_b);
  heap.stop();
  return bench.finish(status, heap);
}
