// C-simulation testbench of top rfm_lm_stream_double_m1024 (vendor csim_design / cosim_design and ctest).
// Usage: tb_rfm_lm_stream_double_m1024 [GOLDEN_DIR]   (default: data/golden/rfm_lm_stream_double_m1024); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/rfm_lm_stream_double_m1024.hpp"
#include "testbench/handoff/rfm_handoff.hpp"

namespace cfg = lmhls::tops::rfm_lm_stream_double_m1024_config;

typedef lmhls::handoff::RfmHandoff<double, cfg::kMaxMatches> Bench;

int main(int argc, char** argv) {
  static Bench b("rfm_lm_stream_double_m1024");  // static: the m_axi arrays are the top's full depth
  if (!b.load(argc, argv)) return b.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = rfm_lm_stream_double_m1024(b.m, b.f0, b.f_out, b.counters, b.costs, b.n, b.residual, b.w1, b.w2, b.solver,
                           b.loss, b.loss_scale, b.tau, b.epsilon, b.max_iterations, b.fd_step);
  heap.stop();
  return b.finish(status, heap);
}
