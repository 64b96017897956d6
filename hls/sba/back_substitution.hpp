// Algorithm 1, line 13: the point steps once the camera steps are known,
//   delta_b_i = V*_i^-1 (eps_b_i - sum_j W_ij^T delta_a_j),
// summed over point i's observation list (the transpose of the CCS) with the point-group schedule of
// compute_v (normal_blocks.hpp): lane l of a group accumulates point g + l, a term every L clocks.
#pragma once

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

template <class T, int MaxPoints, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                            const int obs_camera[MaxObs], const T W[MaxObs * kWBlock],
                            const T Vinv[MaxPoints * kVBlock], const T eps_b[MaxPoints * kPnp],
                            const T delta_a[MaxCameras * kCnp], T delta_b[MaxPoints * kPnp]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
BackSubPointGroups:
  for (int g = 0; g < n; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kPnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    int len[L];
    int kmax = 0;
  BackSubGroupSetup:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
      len[l] = (g + l < n) ? point_ptr[g + l + 1] - point_ptr[g + l] : 0;
      kmax = len[l] > kmax ? len[l] : kmax;
    BackSubGroupClear:
      for (int c = 0; c < kPnp; ++c) acc[l][c] = T(0);
    }
  BackSubGroupTerms:
    for (int k = 0; k < kmax; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
    BackSubGroupLanes:
      for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
        if (k < len[l]) {
          const int o = point_obs[point_ptr[g + l] + k];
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
            acc[l][c] += s;
          }
        }
      }
    }
  BackSubGroupSolve:
    for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
      if (g + l < n) {
        const int i = g + l;
        T rhs[kPnp];
      BackSubRhs:
        for (int c = 0; c < kPnp; ++c) rhs[c] = eps_b[kPnp * i + c] - acc[l][c];
        const T* vi = Vinv + kVBlock * i;
      BackSubSolve:
        for (int r = 0; r < kPnp; ++r) {
          delta_b[kPnp * i + r] = vi[3 * r] * rhs[0] + vi[3 * r + 1] * rhs[1] + vi[3 * r + 2] * rhs[2];
        }
      }
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
