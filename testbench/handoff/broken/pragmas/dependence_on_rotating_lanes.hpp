// Broken on purpose: a DEPENDENCE pragma on rotating lanes. Their shift moves each partial one place a
// trip (a dependence of distance 1); "distance=L" tells the tool it may ignore that.
#pragma once
#include "hls/common/accumulator.hpp"

template <int L>
inline float broken_rotating_sum(const float* x, int n) {
  float acc[L][1];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  lmhls::clear_lanes<float, 1, L>(acc);
BrokenRotatingTerms:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=64
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
    lmhls::add_to_rotating_lanes<float, 1, L>(acc, x + i);
  }
  return lmhls::fold_rotating_lane_entry<float, 1, L>(acc, n % L, 0);
}
