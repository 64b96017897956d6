// C-simulation testbench of top rfm_lm_stream_double_m1024 (vendor csim_design / cosim_design and ctest).
// Usage: tb_rfm_lm_stream_double_m1024 [GOLDEN_DIR]   (default: data/golden/rfm_lm_stream_double_m1024); exit 0 only if every check passes.
#include "hls/tops/rfm_lm_stream_double_m1024.hpp"
#include "testbench/handoff/rfm_handoff.hpp"

int main(int argc, char** argv) {
  return lmhls::handoff::run_rfm_handoff<double, lmhls::tops::rfm_lm_stream_double_m1024_config::kMaxMatches>(argc, argv, "rfm_lm_stream_double_m1024",
                                                                                     &rfm_lm_stream_double_m1024);
}
