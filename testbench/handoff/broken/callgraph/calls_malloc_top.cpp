// Broken on purpose: the top calls the C heap allocator.
#include <cstdlib>
extern "C" float broken_malloc_top(const float v[64], int n) {
#pragma HLS INTERFACE mode=s_axilite port=return
  const int m = n < 1 ? 1 : (n > 64 ? 64 : n);
  float* scratch = static_cast<float*>(std::malloc(sizeof(float) * m));
  float s = 0.0f;
ScratchCopy:
  for (int i = 0; i < m; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=64
    scratch[i] = v[i];
    s += scratch[i];
  }
  std::free(scratch);
  return s;
}
