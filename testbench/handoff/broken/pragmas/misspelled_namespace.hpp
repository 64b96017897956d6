// Broken on purpose: 'HSL' instead of 'HLS'. Vitis HLS (and g++ with -Wno-unknown-pragmas) ignores the
// line silently, so the loop would quietly lose its pipelining.
#pragma once
template <int N>
inline void broken_fill(int v[N]) {
FillValues:
  for (int i = 0; i < N; ++i) {
#pragma HSL PIPELINE II=1
    v[i] = i;
  }
}
