// Broken on purpose: not a thin top. It carries a non-interface pragma and a loop (work belongs in the
// kernel template), mixes two depths on one m_axi bundle, and leaves argument `scale` without an
// INTERFACE pragma. check_hls_vendor_scripts.py must report all three.
#include "testbench/handoff/broken/scripts/rfm_lm_fat_float_m8.hpp"

extern "C" int rfm_lm_fat_float_m8(const float matches[kMaxMatches * 4], float f_out[9], int n, float scale) {
#pragma HLS INTERFACE mode=m_axi port=matches bundle=gmem offset=slave depth=32
#pragma HLS INTERFACE mode=m_axi port=f_out bundle=gmem offset=slave depth=9
#pragma HLS INTERFACE mode=s_axilite port=n
#pragma HLS INTERFACE mode=s_axilite port=return
Copy:
  for (int k = 0; k < 9; ++k) {
#pragma HLS PIPELINE II=1
    f_out[k] = scale * matches[k % (4 * (n > 0 ? n : 1))];
  }
  return 0;
}
