// Valid hls/ code exercising what the source checkers must accept (testbench/handoff/accepted/).
#pragma once

#include <cstdint>
#include <limits>

#include "hls/accepted/valid_helpers.hpp"

namespace accepted {

// Loops in a constexpr function carry no label (C++17 forbids one) and no trip count.
constexpr int levels(int n) {
  int l = 0;
  while ((1 << l) < n) ++l;
  return l;
}

template <class T, int N, int Lanes>
struct Patterns {
  static constexpr int kDepth = levels(Lanes);
  T m[N][N];
  T lane[Lanes];

  // Triangular loop: the inner bound depends on a compile-time-bounded induction variable only.
  void upper_triangle(const T& v) {
  UpperRows:
    for (int r = 0; r < N; ++r) {
#pragma HLS PIPELINE II=1
    UpperCols:
      for (int c = r; c < N; ++c) {
#pragma HLS UNROLL
        m[r][c] = v;
      }
    }
  }

  // Runtime bound with its trip count; old positional and new key=value pragma forms.
  T sum(const T a[N], int n) {
    T part[Lanes];
#pragma HLS ARRAY_PARTITION variable=part complete dim=1
#pragma HLS array_partition variable=lane type=cyclic factor=Lanes dim=1
  ClearParts:
    for (int k = 0; k < Lanes; ++k) part[k] = T(0);
    int k = 0;
  SumTerms:
    for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=N avg=N
#pragma HLS PIPELINE II=1 rewind
#pragma HLS DEPENDENCE variable=part inter RAW distance=Lanes true
      part[k] += a[i];
      k = (k == Lanes - 1) ? 0 : k + 1;
    }
    T s = T(0);
  FoldParts:
    for (int j = 0; j < Lanes; ++j) {
#pragma HLS UNROLL factor=Lanes skip_exit_check
      s += part[j];
    }
    return s;
  }

  // do-while with its trip count; the loop's while is not a second loop.
  int halvings(int x) {
    int count = 0;
  Halve:
    do {
#pragma HLS LOOP_TRIPCOUNT min=1 max=31
      x /= 2;
      ++count;
    } while (x > 0);
    return count;
  }
};

}  // namespace accepted
