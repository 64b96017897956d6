// C-simulation testbench of top sba_backsub_float_p4096 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_backsub_float_p4096 [GOLDEN_DIR]   (default: data/golden/sba_backsub_float_p4096); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_backsub_float_p4096.hpp"
#include "testbench/handoff/back_sub_handoff.hpp"

namespace cfg = lmhls::tops::sba_backsub_float_p4096_config;

typedef lmhls::handoff::BackSubHandoff<float, cfg::kMaxPoints, cfg::kMaxTerms, cfg::kMaxObs, cfg::kMaxCameras,
                                       cfg::kCountDepth, cfg::kPointDepth, cfg::kTermDepth, cfg::kWDepth,
                                       cfg::kDeltaADepth, cfg::kOutDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_backsub_float_p4096");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_backsub_float_p4096(bench.n, bench.m, bench.counts, bench.terms, bench.point_words, bench.w, bench.delta_a,
                        bench.delta_b);
  heap.stop();
  return bench.finish(status, heap);
}
