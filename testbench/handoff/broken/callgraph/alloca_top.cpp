// Broken on purpose: a scratch buffer sized at run time on the stack (alloca).
extern "C" float broken_alloca_top(const float v[64], int n) {
#pragma HLS INTERFACE mode=s_axilite port=return
  const int m = n < 1 ? 1 : (n > 64 ? 64 : n);
  float* scratch = static_cast<float*>(__builtin_alloca(sizeof(float) * m));
  float s = 0.0f;
ScratchCopy:
  for (int i = 0; i < m; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=64
    scratch[i] = v[i];
    s += scratch[i];
  }
  return s;
}
