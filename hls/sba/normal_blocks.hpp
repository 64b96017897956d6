// Algorithm 1, line 4 (seed §3.4): the blocks of J^T J (Sigma_x = I, as in BAL):
//   U_j = sum_i A_ij^T A_ij (9x9),  V_i = sum_j B_ij^T B_ij (3x3),  W_ij = A_ij^T B_ij (9x3).
// U_j sums over camera j's contiguous observations (CCS), V_i over point i's observation list, so neither
// scatters writes. A camera has hundreds of observations: its sum is kept in
// FpuStructure<Fpu>::kAccumulatorLanes interleaved partial sums (observation t feeds lane t mod L), which
// lets one observation enter per clock despite the adder latency, and the lanes are folded by an adder
// tree when the camera ends. Points have few observations: they use the point-group schedule. Both
// schedules are in lane_schedules.hpp.
// U_j and V_i are symmetric: only the upper triangle is accumulated and mirrored.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Upper triangle of M^T M for M = blocks[o] (2 x N, row-major): the term of a Gram sum.
template <class T, int N>
struct GramUpperTerm {
  const T* blocks;
  void operator()(int o, T v[N * (N + 1) / 2]) const {
    const T* M = blocks + 2 * N * o;
    int e = 0;
  GramRows:
    for (int r = 0; r < N; ++r) {
#pragma HLS UNROLL
    GramCols:
      for (int c = r; c < N; ++c) {
#pragma HLS UNROLL
        v[e] = M[r] * M[c] + M[N + r] * M[N + c];
        ++e;
      }
    }
  }
};

// Mirrors a packed upper triangle into the full N x N matrix.
template <class T, int N>
inline void unpack_upper(const T upper[N * (N + 1) / 2], T out[N * N]) {
  int e = 0;
UnpackRows:
  for (int r = 0; r < N; ++r) {
  UnpackCols:
    for (int c = r; c < N; ++c) {
      out[N * r + c] = upper[e];
      out[N * c + r] = upper[e];
      ++e;
    }
  }
}

// Sum over a list of observations of M^T M for M = blocks[o] (2 x N, row-major): out is N x N, on the
// camera-lane schedule (lane_schedules.hpp). obs_list == nullptr means the contiguous range first ..
// first+count-1.
template <class T, int N, int Lanes>
inline void accumulate_gram(const T* blocks, const int* obs_list, int first, int count, T out[N * N]) {
  T upper[N * (N + 1) / 2];
  const GramUpperTerm<T, N> term = {blocks};
  accumulate_lanes<T, N * (N + 1) / 2, Lanes>(obs_list, first, count, term, upper);
  unpack_upper<T, N>(upper, out);
}

// U_j for every camera.
template <class T, int MaxCameras, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus compute_u(int m, const int cam_ptr[MaxCameras + 1], const T A[MaxObs * a_block(Cnp)],
                    T U[MaxCameras * u_block(Cnp)]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
UCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    accumulate_gram<T, Cnp, FpuStructure<Fpu>::kAccumulatorLanes>(A, nullptr, cam_ptr[j],
                                                                   cam_ptr[j + 1] - cam_ptr[j], U + u_block(Cnp) * j);
  }
  return SbaStatus::kOk;
}

// V_i for every point, on the point-group schedule (lane_schedules.hpp): lane l of a group holds point
// g + l, so the L lanes need no fold.
template <class T, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus compute_v(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                    const T B[MaxObs * kBBlock], T V[MaxPoints * kVBlock]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr int kUpper = kPnp * (kPnp + 1) / 2;
  const GramUpperTerm<T, kPnp> term = {B};
VPointGroups:
  for (int g = 0; g < n; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kUpper];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    accumulate_point_group<T, kUpper, L>(g, n, point_ptr, point_obs, term, acc);
  VGroupWrite:
    for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
      if (g + l < n) unpack_upper<T, kPnp>(acc[l], V + kVBlock * (g + l));
    }
  }
  return SbaStatus::kOk;
}

// W_o^T x = B_o^T (A_o x) (3 values) for a 9-vector x without W: A_o x by two 9-input adder trees, then the
// 2-vector through B_o^T (18 + 6 multiplies against W's 27).
template <class T, int Cnp = kCnp>
inline void wt_times(const T a[a_block(Cnp)], const T b[kBBlock], const T x[Cnp], T v[kPnp]) {
  T c0[Cnp], c1[Cnp];
WtTimesRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
    c0[r] = a[r] * x[r];
    c1[r] = a[Cnp + r] * x[r];
  }
  const T u0 = tree_sum<T, Cnp>(c0), u1 = tree_sum<T, Cnp>(c1);
  v[0] = b[0] * u0 + b[3] * u1;
  v[1] = b[1] * u0 + b[4] * u1;
  v[2] = b[2] * u0 + b[5] * u1;
}

// W_o = A_o^T B_o (9x3) of one observation: 54 multiplies, 27 adds.
template <class T, int Cnp = kCnp>
inline void a_transpose_b(const T a[a_block(Cnp)], const T b[kBBlock], T w[w_block(Cnp)]) {
WRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
  WCols:
    for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
      w[kPnp * r + c] = a[r] * b[c] + a[Cnp + r] * b[kPnp + c];
    }
  }
}

// W_ij = A_ij^T B_ij for every observation (no sum: one independent block per clock).
template <class T, int MaxObs, int Cnp = kCnp>
SbaStatus compute_w(int nnz, const T A[MaxObs * a_block(Cnp)], const T B[MaxObs * kBBlock], T W[MaxObs * w_block(Cnp)]) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
WObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    a_transpose_b<T, Cnp>(A + a_block(Cnp) * o, B + kBBlock * o, W + w_block(Cnp) * o);
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
