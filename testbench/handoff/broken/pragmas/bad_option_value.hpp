// Broken on purpose: ARRAY_PARTITION type must be cyclic, block or complete.
#pragma once
template <int N>
inline int broken_partition(const int in[N]) {
  int local[N];
#pragma HLS ARRAY_PARTITION variable=local type=cycle factor=2
  int s = 0;
CopyIn:
  for (int i = 0; i < N; ++i) {
    local[i] = in[i];
    s += local[i];
  }
  return s;
}
