// C-simulation testbench of top sba_stile_ii5_double_c64 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_stile_ii5_double_c64 [GOLDEN_DIR]   (default: data/golden/sba_stile_ii5_double_c64); exit 0 only if every check passes.
#include "hls/tops/sba_stile_ii5_double_c64.hpp"
#include "testbench/handoff/sba_handoff.hpp"

namespace cfg = lmhls::tops::sba_stile_ii5_double_c64_config;

int main(int argc, char** argv) {
  return lmhls::handoff::run_sba_handoff<double, cfg::kMaxCameras, cfg::kMaxObs, cfg::kMaxPairs, cfg::kMaxTerms,
                                         cfg::kIdxDepth, cfg::kBlkDepth>(
      argc, argv, "sba_stile_ii5_double_c64", &sba_stile_ii5_double_c64);
}
