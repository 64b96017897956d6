// Algorithm 1, line 13: the point steps once the camera steps are known,
//   delta_b_i = V*_i^-1 (eps_b_i - sum_j W_ij^T delta_a_j),
// summed over point i's observation list (the transpose of the CCS), L interleaved partial sums per output.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls::sba {

template <class T, int MaxPoints, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                            const int obs_camera[MaxObs], const T W[MaxObs * kWBlock],
                            const T Vinv[MaxPoints * kVBlock], const T eps_b[MaxPoints * kPnp],
                            const T delta_a[MaxCameras * kCnp], T delta_b[MaxPoints * kPnp]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
BackSubPoints:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kPnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  BackSubClear:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    BackSubClearEntries:
      for (int c = 0; c < kPnp; ++c) acc[l][c] = T(0);
    }
    int lane = 0;
  BackSubObservations:
    for (int t = point_ptr[i]; t < point_ptr[i + 1]; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
      const int o = point_obs[t];
      const T* w = W + kWBlock * o;
      const T* da = delta_a + kCnp * obs_camera[o];
    BackSubCols:
      for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
        T s = T(0);
      BackSubRows:
        for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
          s += w[kPnp * r + c] * da[r];
        }
        acc[lane][c] += s;
      }
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
    T rhs[kPnp];
  BackSubFold:
    for (int c = 0; c < kPnp; ++c) {
      T v[L];
    BackSubFoldLanes:
      for (int l = 0; l < L; ++l) v[l] = acc[l][c];
      rhs[c] = eps_b[kPnp * i + c] - tree_reduce<T, L>(v);
    }
    const T* vi = Vinv + kVBlock * i;
  BackSubSolve:
    for (int r = 0; r < kPnp; ++r) {
#pragma HLS UNROLL
      delta_b[kPnp * i + r] = vi[3 * r] * rhs[0] + vi[3 * r + 1] * rhs[1] + vi[3 * r + 2] * rhs[2];
    }
  }
  return SbaStatus::kOk;
}

}  // namespace lmhls::sba
