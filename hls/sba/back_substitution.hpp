// Algorithm 1, line 13: the point steps once the camera steps are known,
//   delta_b_i = V*_i^-1 (eps_b_i - sum_j W_ij^T delta_a_j),
// summed over point i's observation list (the transpose of the CCS) with the point-group schedule of
// lane_schedules.hpp: lane l of a group accumulates point g + l, a term every L clocks. The term W_ij^T delta_a_j
// is read from W (WtDeltaTerm) or, where W is never formed (the matrix-free solve), from the Jacobian blocks
// as B_ij^T (A_ij delta_a_j) (JtDeltaTerm, 18 + 6 multiplies).
#pragma once

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// W_ij^T delta_a_j (3 values) of observation o = (i, j): the term of the point sum.
template <class T>
struct WtDeltaTerm {
  const T* W;
  const int* obs_camera;
  const T* delta_a;
  // Row by row of W_ij (its storage order), the three sums side by side: each v[c] is the same chain in r
  // as a column-by-column loop, but the loads run along memory and the three chains interleave.
  void operator()(int o, T v[kPnp]) const {
    const T* w = W + kWBlock * o;
    const T* da = delta_a + kCnp * obs_camera[o];
    T s0 = T(0), s1 = T(0), s2 = T(0);
  BackSubRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
      s0 += w[kPnp * r] * da[r];
      s1 += w[kPnp * r + 1] * da[r];
      s2 += w[kPnp * r + 2] * da[r];
    }
    v[0] = s0;
    v[1] = s1;
    v[2] = s2;
  }
};

// B_ij^T (A_ij delta_a_j) of observation o = (i, j): the same term from the Jacobian blocks, A_o at
// A + a_stride o and B_o at B + b_stride o (camera order: 18 and 6; point order, A then B in one block:
// kJBlock for both), camera[o] the camera of o.
template <class T>
struct JtDeltaTerm {
  const T* A;
  const T* B;
  int a_stride, b_stride;
  const int* camera;
  const T* delta_a;
  void operator()(int o, T v[kPnp]) const {
    const T* a = A + a_stride * o;
    const T* b = B + b_stride * o;
    wt_times(a, b, delta_a + kCnp * camera[o], v);
  }
};

// delta_b for points 0 .. n-1 (a range by offsetting point_ptr, Vinv, eps_b and delta_b) with the term
// W_ij^T delta_a_j of `term` (WtDeltaTerm or JtDeltaTerm).
template <class T, int MaxPoints, int MaxObs, class Term, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_with(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                                 const Term& term, const T Vinv[MaxPoints * kVBlock], const T eps_b[MaxPoints * kPnp],
                                 T delta_b[MaxPoints * kPnp]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
BackSubPointGroups:
  for (int g = 0; g < n; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kPnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    accumulate_point_group<T, kPnp, L>(g, n, point_ptr, point_obs, term, acc);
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

template <class T, int MaxPoints, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                            const int obs_camera[MaxObs], const T W[MaxObs * kWBlock],
                            const T Vinv[MaxPoints * kVBlock], const T eps_b[MaxPoints * kPnp],
                            const T delta_a[MaxCameras * kCnp], T delta_b[MaxPoints * kPnp]) {
  const WtDeltaTerm<T> term = {W, obs_camera, delta_a};
  return back_substitution_with<T, MaxPoints, MaxObs, WtDeltaTerm<T>, Fpu>(n, point_ptr, point_obs, term, Vinv, eps_b,
                                                                          delta_b);
}

// The same from the Jacobian blocks (W never formed), in camera order.
template <class T, int MaxPoints, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_jacobian(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                                     const int obs_camera[MaxObs], const T A[MaxObs * kABlock],
                                     const T B[MaxObs * kBBlock], const T Vinv[MaxPoints * kVBlock],
                                     const T eps_b[MaxPoints * kPnp], const T delta_a[MaxCameras * kCnp],
                                     T delta_b[MaxPoints * kPnp]) {
  const JtDeltaTerm<T> term = {A, B, kABlock, kBBlock, obs_camera, delta_a};
  return back_substitution_with<T, MaxPoints, MaxObs, JtDeltaTerm<T>, Fpu>(n, point_ptr, point_obs, term, Vinv, eps_b,
                                                                          delta_b);
}

// The same from A and B in point order (matrix_free_point_order's ABp; point_cam the camera of each
// position): every point's blocks are contiguous, so they stream.
template <class T, int MaxPoints, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_point_order(int n, const int point_ptr[MaxPoints + 1], const int point_cam[MaxObs],
                                        const T ABp[MaxObs * kJBlock], const T Vinv[MaxPoints * kVBlock],
                                        const T eps_b[MaxPoints * kPnp], const T delta_a[MaxCameras * kCnp],
                                        T delta_b[MaxPoints * kPnp]) {
  const JtDeltaTerm<T> term = {ABp, ABp + kABlock, kJBlock, kJBlock, point_cam, delta_a};
  return back_substitution_with<T, MaxPoints, MaxObs, JtDeltaTerm<T>, Fpu>(n, point_ptr, nullptr, term, Vinv, eps_b,
                                                                          delta_b);
}

}  // namespace sba
}  // namespace lmhls
