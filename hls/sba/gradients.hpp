// Algorithm 1, line 5: the right-hand side J^T eps of the normal equations, split into
//   eps_a_j = sum_i A_ij^T eps_ij (9 per camera)   and   eps_b_i = sum_j B_ij^T eps_ij (3 per point).
// With eps = x - x^ and J = dx^/dP this is minus the gradient of the cost 1/2 |eps|^2, so the LM step
// delta solves (J^T J + damping) delta = J^T eps and the parameters move to P + delta.
// Sums use the schedules of lane_schedules.hpp: L partial sums per camera, L points per group for eps_b.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// M^T e for M = blocks[o] (2 x N) and e = error[o] (2): the term of a gradient sum.
template <class T, int N>
struct GradientTerm {
  const T* blocks;
  const T* error;
  void operator()(int o, T v[N]) const {
    const T* M = blocks + 2 * N * o;
    const T e0 = error[2 * o], e1 = error[2 * o + 1];
  GradientRows:
    for (int r = 0; r < N; ++r) {
#pragma HLS UNROLL
      v[r] = M[r] * e0 + M[N + r] * e1;
    }
  }
};

// sum over a list of observations of M^T e (camera-lane schedule, lane_schedules.hpp).
template <class T, int N, int Lanes>
inline void accumulate_gradient(const T* blocks, const T* error, const int* obs_list, int first, int count,
                                T out[N]) {
  const GradientTerm<T, N> term = {blocks, error};
  accumulate_lanes<T, N, Lanes>(obs_list, first, count, term, out);
}

template <class T, int MaxCameras, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus compute_eps_a(int m, const int cam_ptr[MaxCameras + 1], const T A[MaxObs * a_block(Cnp)],
                        const T error[MaxObs * kMnp], T eps_a[MaxCameras * Cnp]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
EpsACameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    accumulate_gradient<T, Cnp, FpuStructure<Fpu>::kAccumulatorLanes>(
        A, error, nullptr, cam_ptr[j], cam_ptr[j + 1] - cam_ptr[j], eps_a + Cnp * j);
  }
  return SbaStatus::kOk;
}

// eps_b with the point-group schedule (lane_schedules.hpp): lane l holds point g + l.
template <class T, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus compute_eps_b(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                        const T B[MaxObs * kBBlock], const T error[MaxObs * kMnp], T eps_b[MaxPoints * kPnp]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  const GradientTerm<T, kPnp> term = {B, error};
EpsBPointGroups:
  for (int g = 0; g < n; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kPnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    accumulate_point_group<T, kPnp, L>(g, n, point_ptr, point_obs, term, acc);
  EpsBGroupWrite:
    for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
      if (g + l < n) {
      EpsBWriteRows:
        for (int r = 0; r < kPnp; ++r) eps_b[kPnp * (g + l) + r] = acc[l][r];
      }
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
