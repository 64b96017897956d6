// Broken on purpose: the loop bound n is a runtime value and the loop has no LOOP_TRIPCOUNT.
#pragma once
template <class T, int MaxN>
inline T broken_dot(const T a[MaxN], const T b[MaxN], int n) {
  T s = T(0);
DotTerms:
  for (int i = 0; i < n; ++i) {
#pragma HLS PIPELINE II=1
    s += a[i] * b[i];
  }
  return s;
}
