// Algorithm 1, line 11: right-hand side of the reduced camera system, e_j = eps_a_j - sum_i Y_ij eps_b_i,
// summed over camera j's contiguous observations with L interleaved partial sums per output (the
// camera-lane schedule of lane_schedules.hpp).
// Without Y (the matrix-free solve, matrix_free_product.hpp): Y_ij eps_b_i = W_ij V*_i^-1 eps_b_i
// = A_ij^T (B_ij t_i) with t_i = V*_i^-1 eps_b_i solved once per point (v_inverse.hpp, apply_v_inverse):
// 6 + 18 multiplies from A, B and t (reduced_rhs_jacobian), where Y takes 27 once formed.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Y_o eps_b_i (9 values) of observation o = (i, j): the term of camera j's sum.
template <class T>
struct YEpsTerm {
  const T* Y;
  const int* obs_point;
  const T* eps_b;
  void operator()(int o, T v[kCnp]) const {
    const T* y = Y + kWBlock * o;
    const T* eb = eps_b + kPnp * obs_point[o];
  RhsRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
      v[r] = y[3 * r] * eb[0] + y[3 * r + 1] * eb[1] + y[3 * r + 2] * eb[2];
    }
  }
};

// A_o^T (B_o t_i) (9 values), the same term from the Jacobian blocks and t_i = V*_i^-1 eps_b_i.
template <class T>
struct JtTTerm {
  const T* A;
  const T* B;
  const int* obs_point;
  const T* t;
  void operator()(int o, T v[kCnp]) const {
    const T* a = A + kABlock * o;
    const T* b = B + kBBlock * o;
    const T* ti = t + kPnp * obs_point[o];
    const T y0 = b[0] * ti[0] + b[1] * ti[1] + b[2] * ti[2];
    const T y1 = b[3] * ti[0] + b[4] * ti[1] + b[5] * ti[2];
  RhsJRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
      v[r] = a[r] * y0 + a[kCnp + r] * y1;
    }
  }
};

// e_j = eps_a_j - sum over camera j's observations of term(o), cameras 0 .. m-1 (a range by offsetting
// cam_ptr, eps_a and e), on the camera-lane schedule (lane_schedules.hpp).
template <class T, int MaxCameras, int MaxObs, class Term, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs_with(int m, const int cam_ptr[MaxCameras + 1], const T eps_a[MaxCameras * kCnp],
                           const Term& term, T e[MaxCameras * kCnp]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
RhsCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T sum[kCnp];
    accumulate_lanes<T, kCnp, FpuStructure<Fpu>::kAccumulatorLanes>(nullptr, cam_ptr[j], cam_ptr[j + 1] - cam_ptr[j],
                                                                   term, sum);
  RhsSubtract:
    for (int r = 0; r < kCnp; ++r) e[kCnp * j + r] = eps_a[kCnp * j + r] - sum[r];
  }
  return SbaStatus::kOk;
}

template <class T, int MaxCameras, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                      const T eps_a[MaxCameras * kCnp], const T Y[MaxObs * kWBlock],
                      const T eps_b[MaxPoints * kPnp], T e[MaxCameras * kCnp]) {
  const YEpsTerm<T> term = {Y, obs_point, eps_b};
  return reduced_rhs_with<T, MaxCameras, MaxObs, YEpsTerm<T>, Fpu>(m, cam_ptr, eps_a, term, e);
}

// e = eps_a - sum_i A_ij^T (B_ij t_i), t_i = V*_i^-1 eps_b_i, from the Jacobian blocks.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs_jacobian(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                               const T eps_a[MaxCameras * kCnp], const T A[MaxObs * kABlock],
                               const T B[MaxObs * kBBlock], const T t[MaxPoints * kPnp], T e[MaxCameras * kCnp]) {
  const JtTTerm<T> term = {A, B, obs_point, t};
  return reduced_rhs_with<T, MaxCameras, MaxObs, JtTTerm<T>, Fpu>(m, cam_ptr, eps_a, term, e);
}

}  // namespace sba
}  // namespace lmhls
