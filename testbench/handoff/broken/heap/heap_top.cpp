// Broken on purpose: a top that allocates its scratch buffer on the heap. Its result is right, so only
// the zero-allocation check of the hand-off harness can reject it.
#include "testbench/handoff/broken/heap/heap_top.hpp"

extern "C" float broken_heap_top(const float v[kBrokenHeapMax], int n) {
#pragma HLS INTERFACE mode=m_axi port=v bundle=gmem offset=slave depth=kBrokenHeapMax
#pragma HLS INTERFACE mode=s_axilite port=v
#pragma HLS INTERFACE mode=s_axilite port=n
#pragma HLS INTERFACE mode=s_axilite port=return
  const int m = n < 1 ? 1 : (n > kBrokenHeapMax ? kBrokenHeapMax : n);
  float* scratch = new float[m];
  float s = 0.0f;
Copy:
  for (int i = 0; i < m; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kBrokenHeapMax
    scratch[i] = v[i];
    s += scratch[i];
  }
  delete[] scratch;
  return s;
}
