// C-simulation testbench of top sba_stile_ii4_double_c64 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_stile_ii4_double_c64 [GOLDEN_DIR]   (default: data/golden/sba_stile_ii4_double_c64); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_stile_ii4_double_c64.hpp"
#include "testbench/handoff/sba_handoff.hpp"

namespace cfg = lmhls::tops::sba_stile_ii4_double_c64_config;

typedef lmhls::handoff::SbaHandoff<double, cfg::kMaxCameras, cfg::kMaxObs, cfg::kMaxPairs, cfg::kMaxTerms,
                                   cfg::kMaxRowObs, cfg::kPairDepth, cfg::kTermDepth, cfg::kUDepth, cfg::kYDepth, cfg::kWDepth,
                                   cfg::kOutDepth>
    Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_stile_ii4_double_c64");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_stile_ii4_double_c64(bench.m, bench.num_pairs, bench.mu, bench.damping, bench.lo, bench.hi, bench.pairs,
                                    bench.terms, bench.u, bench.y, bench.w, bench.s);
  heap.stop();
  return bench.finish(status, heap);
}
