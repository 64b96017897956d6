// Broken on purpose: PIPELIEN is not a Vitis HLS pragma.
#pragma once
template <int N>
inline void broken_fill(int v[N]) {
FillValues:
  for (int i = 0; i < N; ++i) {
#pragma HLS PIPELIEN II=1
    v[i] = i;
  }
}
