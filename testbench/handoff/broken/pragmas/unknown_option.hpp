// Broken on purpose: UNROLL has no option 'factr' (it is 'factor').
#pragma once
template <int N>
inline void broken_fill(int v[N]) {
FillValues:
  for (int i = 0; i < N; ++i) {
#pragma HLS UNROLL factr=2
    v[i] = i;
  }
}
