// Broken on purpose: the loop over the lanes has no label.
#pragma once
template <class T, int N>
inline T broken_sum(const T v[N]) {
  T s = T(0);
  for (int i = 0; i < N; ++i) {
#pragma HLS UNROLL
    s += v[i];
  }
  return s;
}
