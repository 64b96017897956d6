// C-simulation testbench of top sba_vinv_float_p262144 (vendor csim_design / cosim_design and ctest).
// Usage: tb_sba_vinv_float_p262144 [GOLDEN_DIR]   (default: data/golden/sba_vinv_float_p262144); exit 0 only if every check passes.
// The top is called directly from main (co-simulation swaps exactly that call for the RTL).
#include "hls/tops/sba_vinv_float_p262144.hpp"
#include "testbench/handoff/v_inverse_handoff.hpp"

namespace cfg = lmhls::tops::sba_vinv_float_p262144_config;

typedef lmhls::handoff::VInverseHandoff<float, cfg::kMaxPoints, cfg::kInDepth, cfg::kOutDepth> Bench;

int main(int argc, char** argv) {
  static Bench bench("sba_vinv_float_p262144");  // static: the m_axi arrays are several MiB
  if (!bench.load(argc, argv)) return bench.exit_code();
  lmhls::handoff::HeapCheck heap;
  const int status = sba_vinv_float_p262144(bench.n, bench.mu, bench.damping, bench.lo, bench.hi, bench.v, bench.vinv);
  heap.stop();
  return bench.finish(status, heap);
}
