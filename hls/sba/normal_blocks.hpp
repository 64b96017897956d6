// Algorithm 1, line 4 (seed §3.4): the blocks of J^T J (Sigma_x = I, as in BAL):
//   U_j = sum_i A_ij^T A_ij (9x9),  V_i = sum_j B_ij^T B_ij (3x3),  W_ij = A_ij^T B_ij (9x3).
// U_j sums over camera j's contiguous observations (CCS), V_i over point i's observation list, so neither
// scatters writes. A camera has hundreds of observations: its sum is kept in
// FpuStructure<Fpu>::kAccumulatorLanes interleaved partial sums (observation t feeds lane t mod L), which
// lets one observation enter per clock despite the adder latency, and the lanes are folded by an adder
// tree when the camera ends. Points have few observations: see compute_v for the point-group schedule.
// U_j and V_i are symmetric: only the upper triangle is accumulated and mirrored.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Sum over a list of observations of M^T M for M = blocks[o] (2 x N, row-major): out is N x N.
// obs_list == nullptr means the contiguous range first .. first+count-1.
template <class T, int N, int Lanes>
inline void accumulate_gram(const T* blocks, const int* obs_list, int first, int count, T out[N * N]) {
  constexpr int kUpper = N * (N + 1) / 2;
  T acc[Lanes][kUpper];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
GramClear:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
  GramClearEntries:
    for (int e = 0; e < kUpper; ++e) acc[l][e] = T(0);
  }
  int lane = 0;
GramTerms:
  for (int t = 0; t < count; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=Lanes true
    const int o = obs_list ? obs_list[first + t] : first + t;
    const T* M = blocks + 2 * N * o;
    int e = 0;
  GramRows:
    for (int r = 0; r < N; ++r) {
#pragma HLS UNROLL
    GramCols:
      for (int c = r; c < N; ++c) {
#pragma HLS UNROLL
        acc[lane][e] += M[r] * M[c] + M[N + r] * M[N + c];
        ++e;
      }
    }
    lane = (lane == Lanes - 1) ? 0 : lane + 1;
  }
  int e = 0;
GramFoldRows:
  for (int r = 0; r < N; ++r) {
  GramFoldCols:
    for (int c = r; c < N; ++c) {
      T v[Lanes];
    GramFoldLanes:
      for (int l = 0; l < Lanes; ++l) v[l] = acc[l][e];
      const T s = tree_reduce<T, Lanes>(v);
      out[N * r + c] = s;
      out[N * c + r] = s;
      ++e;
    }
  }
}

// U_j for every camera.
template <class T, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus compute_u(int m, const int cam_ptr[MaxCameras + 1], const T A[MaxObs * kABlock],
                    T U[MaxCameras * kUBlock]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
UCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    accumulate_gram<T, kCnp, FpuStructure<Fpu>::kAccumulatorLanes>(A, nullptr, cam_ptr[j],
                                                                   cam_ptr[j + 1] - cam_ptr[j], U + kUBlock * j);
  }
  return SbaStatus::kOk;
}

// V_i for every point. A point has few observations (2..~40, often 3-5), too few to amortise a lane fold
// per point, so the L lanes hold L different points instead: a group of L consecutive points is processed
// round-robin, term k of point g + l entering lane l at clock k * L + l. Each lane then sees a new term
// every L clocks (= the adder latency, no stall) and ends holding its point's complete sum: no fold. A
// group takes L * (its longest list) clocks; shorter lists leave their lane idle (counted by the model).
template <class T, int MaxPoints, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus compute_v(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                    const T B[MaxObs * kBBlock], T V[MaxPoints * kVBlock]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr int kUpper = kPnp * (kPnp + 1) / 2;
VPointGroups:
  for (int g = 0; g < n; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kUpper];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    int len[L];
    int kmax = 0;
  VGroupSetup:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
      len[l] = (g + l < n) ? point_ptr[g + l + 1] - point_ptr[g + l] : 0;
      kmax = len[l] > kmax ? len[l] : kmax;
    VGroupClear:
      for (int e = 0; e < kUpper; ++e) acc[l][e] = T(0);
    }
  VGroupTerms:
    for (int k = 0; k < kmax; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
    VGroupLanes:
      for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
        if (k < len[l]) {
          const T* M = B + kBBlock * point_obs[point_ptr[g + l] + k];
          int e = 0;
        VGramRows:
          for (int r = 0; r < kPnp; ++r) {
#pragma HLS UNROLL
          VGramCols:
            for (int c = r; c < kPnp; ++c) {
#pragma HLS UNROLL
              acc[l][e] += M[r] * M[c] + M[kPnp + r] * M[kPnp + c];
              ++e;
            }
          }
        }
      }
    }
  VGroupWrite:
    for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
      if (g + l < n) {
        T* out = V + kVBlock * (g + l);
        int e = 0;
      VWriteRows:
        for (int r = 0; r < kPnp; ++r) {
        VWriteCols:
          for (int c = r; c < kPnp; ++c) {
            out[kPnp * r + c] = acc[l][e];
            out[kPnp * c + r] = acc[l][e];
            ++e;
          }
        }
      }
    }
  }
  return SbaStatus::kOk;
}

// W_ij = A_ij^T B_ij for every observation (no sum: one independent block per clock).
template <class T, int MaxObs>
SbaStatus compute_w(int nnz, const T A[MaxObs * kABlock], const T B[MaxObs * kBBlock], T W[MaxObs * kWBlock]) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
WObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    const T* a = A + kABlock * o;
    const T* b = B + kBBlock * o;
    T* w = W + kWBlock * o;
  WRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
    WCols:
      for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
        w[kPnp * r + c] = a[r] * b[c] + a[kCnp + r] * b[kPnp + c];
      }
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
