// Broken on purpose: the sum runs to i <= n, one element past what the caller passes. The bound is a
// run-time value, so no compile-time check sees it; the AddressSanitizer build of the C-sim does.
#include "testbench/handoff/broken/sanitize/oob_top.hpp"

extern "C" float broken_oob_top(const float v[kBrokenOobMax], int n) {
#pragma HLS INTERFACE mode=m_axi port=v bundle=gmem offset=slave depth=kBrokenOobMax
#pragma HLS INTERFACE mode=s_axilite port=v
#pragma HLS INTERFACE mode=s_axilite port=n
#pragma HLS INTERFACE mode=s_axilite port=return
  float s = 0.0f;
Sum:
  for (int i = 0; i <= n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kBrokenOobMax
    s += v[i];
  }
  return s;
}
