// Algorithm 1, line 11: right-hand side of the reduced camera system, e_j = eps_a_j - sum_i Y_ij eps_b_i,
// summed over camera j's contiguous observations with L interleaved partial sums per output.
// Without Y (the matrix-free solve, matrix_free_product.hpp): Y_ij eps_b_i = W_ij V*_i^-1 eps_b_i
// = A_ij^T (B_ij t_i) with t_i = V*_i^-1 eps_b_i solved once per point (v_inverse.hpp, apply_v_inverse):
// 6 + 18 multiplies from A, B and t (reduced_rhs_jacobian), where Y takes 27 once formed.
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

// e = eps_a - sum_i A_ij^T (B_ij t_i), t_i = V*_i^-1 eps_b_i, from the Jacobian blocks, cameras 0 .. m-1 (a
// range by offsetting cam_ptr, eps_a and e), with the schedule of reduced_rhs.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs_jacobian(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                               const T eps_a[MaxCameras * kCnp], const T A[MaxObs * kABlock],
                               const T B[MaxObs * kBBlock], const T t[MaxPoints * kPnp], T e[MaxCameras * kCnp]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
RhsJCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T acc[L][kCnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  RhsJClear:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    RhsJClearEntries:
      for (int r = 0; r < kCnp; ++r) acc[l][r] = T(0);
    }
    int lane = 0;
  RhsJObservations:
    for (int o = cam_ptr[j]; o < cam_ptr[j + 1]; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
      const T* a = A + kABlock * o;
      const T* b = B + kBBlock * o;
      const T* ti = t + kPnp * obs_point[o];
      const T y0 = b[0] * ti[0] + b[1] * ti[1] + b[2] * ti[2];
      const T y1 = b[3] * ti[0] + b[4] * ti[1] + b[5] * ti[2];
    RhsJRows:
      for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
        acc[lane][r] += a[r] * y0 + a[kCnp + r] * y1;
      }
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
  RhsJFold:
    for (int r = 0; r < kCnp; ++r) {
      T v[L];
    RhsJFoldLanes:
      for (int l = 0; l < L; ++l) v[l] = acc[l][r];
      e[kCnp * j + r] = eps_a[kCnp * j + r] - tree_reduce<T, L>(v);
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
