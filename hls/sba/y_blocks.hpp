// Algorithm 1, line 9: Y_ij = W_ij V*_i^-1 (9x3 times 3x3) for every observation, independent blocks at
// one per clock (the seed's Y kernel, §3.5).
#pragma once

#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

template <class T, int MaxPoints, int MaxObs>
SbaStatus y_blocks(int nnz, const int obs_point[MaxObs], const T W[MaxObs * kWBlock],
                   const T Vinv[MaxPoints * kVBlock], T Y[MaxObs * kWBlock]) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
YObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    const T* w = W + kWBlock * o;
    const T* vi = Vinv + kVBlock * obs_point[o];
    T* y = Y + kWBlock * o;
  YRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
    YCols:
      for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
        y[kPnp * r + c] = w[kPnp * r] * vi[c] + w[kPnp * r + 1] * vi[kPnp + c] + w[kPnp * r + 2] * vi[2 * kPnp + c];
      }
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
