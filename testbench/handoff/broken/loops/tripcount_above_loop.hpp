// Broken on purpose: LOOP_TRIPCOUNT written above the loop instead of inside its body, where it
// describes nothing (and the loop itself then has no trip count either).
#pragma once
template <class T, int MaxN>
inline T broken_sum(const T a[MaxN], int n) {
  T s = T(0);
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxN
SumTerms:
  for (int i = 0; i < n; ++i) s += a[i];
  return s;
}
