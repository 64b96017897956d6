// Algorithm 1, line 11: right-hand side of the reduced camera system, e_j = eps_a_j - sum_i Y_ij eps_b_i,
// summed over camera j's contiguous observations with L interleaved partial sums per output.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

template <class T, int MaxCameras, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                      const T eps_a[MaxCameras * kCnp], const T Y[MaxObs * kWBlock],
                      const T eps_b[MaxPoints * kPnp], T e[MaxCameras * kCnp]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
RhsCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T acc[L][kCnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  RhsClear:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    RhsClearEntries:
      for (int r = 0; r < kCnp; ++r) acc[l][r] = T(0);
    }
    int lane = 0;
  RhsObservations:
    for (int o = cam_ptr[j]; o < cam_ptr[j + 1]; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
      const T* y = Y + kWBlock * o;
      const T* eb = eps_b + kPnp * obs_point[o];
    RhsRows:
      for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
        acc[lane][r] += y[3 * r] * eb[0] + y[3 * r + 1] * eb[1] + y[3 * r + 2] * eb[2];
      }
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
  RhsFold:
    for (int r = 0; r < kCnp; ++r) {
      T v[L];
    RhsFoldLanes:
      for (int l = 0; l < L; ++l) v[l] = acc[l][r];
      e[kCnp * j + r] = eps_a[kCnp * j + r] - tree_reduce<T, L>(v);
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
