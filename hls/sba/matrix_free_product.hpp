// The reduced camera system without S (--solver matrix-free): the CG product and the Schur-Jacobi
// preconditioner from the Jacobian blocks themselves (Agarwal, Snavely, Seitz & Szeliski 2010, §4, the
// "implicit Schur complement" that Ceres's ITERATIVE_SCHUR uses), for problems whose S has tens of terms per
// observation or does not fit memory.
//
// Derivation. Observation (i, j) has the blocks A_ij = dx/da_j (2x9) and B_ij = dx/db_i (2x3), so
//   U_j = sum_i A_ij^T A_ij,   V_i = sum_j B_ij^T B_ij,   W_ij = A_ij^T B_ij,
// and with U*, V* the damped blocks the reduced matrix is S = U* - W V*^-1 W^T. Its product with p is
//   S p = U* p - W t,   t_i = V*_i^-1 sum_j W_ij^T p_j = V*_i^-1 sum_j B_ij^T (A_ij p_j),
//   (W t)_j = sum_i A_ij^T (B_ij t_i),
// so each observation passes a 2-vector: u_ij = A_ij p_j into its point's sum, y_ij = B_ij t_i back into its
// camera's. That is 18 + 6 multiplies one way and 6 + 18 the other from the 24 words of A and B, where the
// same product from W takes 27 + 27 from 27 words, and W need never be stored at all.
// The Schur-Jacobi blocks (Ceres's SCHUR_JACOBI), the diagonal tiles of S, follow the same way:
//   S_jj = U*_j - sum_i W_ij V*_i^-1 W_ij^T = U*_j - sum_i A_ij^T M_ij A_ij,   M_ij = B_ij V*_i^-1 B_ij^T (2x2),
// 18 + 9 multiplies for M, 36 for M A and 2 x 45 for the symmetric 9x9 term's upper triangle, against 243
// for Y_ij W_ij^T.
//
// Layout. The Jacobian writes A and B in camera order (cam_ptr), which is what the preconditioner's per-camera
// sums read. The product needs a point's blocks together to form t_i and then use it, so A and B are copied
// into point order once (matrix_free_point_order: A then B, kJBlock = 24 words per observation) and each
// product reads them once, as one stream; a camera-order pass would read them twice.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// ABp_k = [A_o, B_o] with o = point_obs[k], k = 0 .. nnz-1 (a range by offsetting point_obs and ABp).
template <class T, int MaxObs, int Cnp = kCnp>
inline void matrix_free_point_order(int nnz, const int point_obs[MaxObs], const T A[MaxObs * a_block(Cnp)],
                                    const T B[MaxObs * kBBlock], T ABp[MaxObs * j_block(Cnp)]) {
MatFreeReorder:
  for (int k = 0; k < nnz; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    const T* a = A + a_block(Cnp) * point_obs[k];
    const T* b = B + kBBlock * point_obs[k];
    T* out = ABp + j_block(Cnp) * k;
  MatFreeReorderA:
    for (int e = 0; e < a_block(Cnp); ++e) out[e] = a[e];
  MatFreeReorderB:
    for (int e = 0; e < kBBlock; ++e) out[a_block(Cnp) + e] = b[e];
  }
}

// The point pass of the product, A and B read once: for each point i of 0 .. n-1 (a range by offsetting
// point_ptr and Vinv; ABp and point_cam, the camera of each point-ordered block, are indexed by position)
//   u_k = A_k p_{cam k},  t_i = V*_i^-1 sum_k B_k^T u_k,  then  acc_{cam k} -= A_k^T (B_k t_i)
// over the same blocks. acc (9 per camera) is accumulated into: its caller zeroes it, and
// q = U* p + acc (matrix_free_product).
// Schedule: u_k by two 9-input adder trees (wt_times, normal_blocks.hpp), so the k loop carries one addition
// per block; in hardware it runs at II = the adder latency per block unless points are interleaved on lanes
// as lane_schedules.hpp's point groups do. That schedule is not built (the product has no cycle model).
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp>
inline void matrix_free_point_pass(int n, const int point_ptr[MaxPoints + 1], const int point_cam[MaxObs],
                                   const T ABp[MaxObs * j_block(Cnp)], const T Vinv[MaxPoints * kVBlock],
                                   const T p[MaxCameras * Cnp], T acc[MaxCameras * Cnp]) {
MatFreePoints:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T s0 = T(0), s1 = T(0), s2 = T(0);
  MatFreeGather:
    for (int k = point_ptr[i]; k < point_ptr[i + 1]; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
      const T* a = ABp + j_block(Cnp) * k;
      T v[kPnp];
      wt_times<T, Cnp>(a, a + a_block(Cnp), p + Cnp * point_cam[k], v);
      s0 += v[0];
      s1 += v[1];
      s2 += v[2];
    }
    const T* vi = Vinv + kVBlock * i;
    const T t0 = vi[0] * s0 + vi[1] * s1 + vi[2] * s2;
    const T t1 = vi[3] * s0 + vi[4] * s1 + vi[5] * s2;
    const T t2 = vi[6] * s0 + vi[7] * s1 + vi[8] * s2;
  MatFreeScatter:
    for (int k = point_ptr[i]; k < point_ptr[i + 1]; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
      const T* a = ABp + j_block(Cnp) * k;
      const T* b = a + a_block(Cnp);
      const T y0 = b[0] * t0 + b[1] * t1 + b[2] * t2;
      const T y1 = b[3] * t0 + b[4] * t1 + b[5] * t2;
      T* aj = acc + Cnp * point_cam[k];
    MatFreeScatterRows:
      for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
        aj[r] -= a[r] * y0 + a[Cnp + r] * y1;
      }
    }
  }
}

// q_j = U*_j p_j + acc_j for cameras 0 .. m-1 (a range by offsetting Ustar, p, acc and q).
template <class T, int MaxCameras, int Cnp = kCnp>
inline void matrix_free_camera_pass(int m, const T Ustar[MaxCameras * u_block(Cnp)], const T p[MaxCameras * Cnp],
                                    const T acc[MaxCameras * Cnp], T q[MaxCameras * Cnp]) {
MatFreeCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    const T* u = Ustar + u_block(Cnp) * j;
    const T* pj = p + Cnp * j;
  MatFreeURows:
    for (int r = 0; r < Cnp; ++r) {
#pragma HLS PIPELINE II=1
      q[Cnp * j + r] = tile_row_sum<T, Cnp>(u, r, pj) + acc[Cnp * j + r];
    }
  }
}

// q = S p = U* p - W (V*^-1 (W^T p)) from A and B in point order (matrix_free_point_order) and the camera
// of each block: the point pass into acc (9m words of working storage), then the cameras.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp>
inline void matrix_free_product(int m, int n, const int point_ptr[MaxPoints + 1], const int point_cam[MaxObs],
                                const T Ustar[MaxCameras * u_block(Cnp)], const T ABp[MaxObs * j_block(Cnp)],
                                const T Vinv[MaxPoints * kVBlock], const T p[MaxCameras * Cnp],
                                T acc[MaxCameras * Cnp], T q[MaxCameras * Cnp]) {
MatFreeClear:
  for (int i = 0; i < Cnp * m; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=Cnp*MaxCameras
#pragma HLS PIPELINE II=1
    acc[i] = T(0);
  }
  matrix_free_point_pass<T, MaxCameras, MaxPoints, MaxObs, Cnp>(n, point_ptr, point_cam, ABp, Vinv, p, acc);
  matrix_free_camera_pass<T, MaxCameras, Cnp>(m, Ustar, p, acc, q);
}

// The matrix-free product as a callable the CG loop takes (a template argument, no virtual call).
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp>
struct MatrixFreeOperator {
  int m, n;
  const int *point_ptr, *point_cam;
  const T *Ustar, *ABp, *Vinv;
  T* acc;  // 9m words of working storage
  void operator()(const T* p, T* q) const {
    matrix_free_product<T, MaxCameras, MaxPoints, MaxObs, Cnp>(m, n, point_ptr, point_cam, Ustar, ABp, Vinv, p, acc, q);
  }
};

// Upper triangle of A_o^T M_o A_o with M_o = B_o Vi B_o^T, Vi = V*_i^-1 of the observation's point: the term
// of a Schur-Jacobi block's sum (M is 2x2 symmetric, so the term is symmetric and its upper 45 entries are
// all there is).
template <class T, int Cnp = kCnp>
inline void schur_upper_term(const T a[a_block(Cnp)], const T b[kBBlock], const T vi[kVBlock],
                             T v[Cnp * (Cnp + 1) / 2]) {
  T bv[kBBlock];  // B V*^-1 (2x3)
SchurBV:
  for (int r = 0; r < kMnp; ++r) {
#pragma HLS UNROLL
  SchurBVCols:
    for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
      bv[kPnp * r + c] = b[kPnp * r] * vi[c] + b[kPnp * r + 1] * vi[kPnp + c] + b[kPnp * r + 2] * vi[2 * kPnp + c];
    }
  }
  const T m00 = bv[0] * b[0] + bv[1] * b[1] + bv[2] * b[2];
  const T m01 = bv[0] * b[3] + bv[1] * b[4] + bv[2] * b[5];
  const T m11 = bv[3] * b[3] + bv[4] * b[4] + bv[5] * b[5];
  T n0[Cnp], n1[Cnp];  // M A (2x9)
SchurMA:
  for (int c = 0; c < Cnp; ++c) {
#pragma HLS UNROLL
    n0[c] = m00 * a[c] + m01 * a[Cnp + c];
    n1[c] = m01 * a[c] + m11 * a[Cnp + c];
  }
  int e = 0;
SchurRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
  SchurCols:
    for (int c = r; c < Cnp; ++c) {
#pragma HLS UNROLL
      v[e] = a[r] * n0[c] + a[Cnp + r] * n1[c];
      ++e;
    }
  }
}

// Observations of a camera whose V*^-1 blocks are fetched together before their terms are summed: the
// fetches are gathers from anywhere in V*^-1 (one block per point), and a burst of independent fetches
// overlaps their latency where one fetch per term would wait for each (a load stage ahead of the MAC stage).
constexpr int kSchurGatherChunk = 32;

// The diagonal tiles of S without S: D_j = U*_j - sum_{o in camera j} A_o^T M_o A_o, for cameras 0 .. m-1
// (a range by offsetting cam_ptr, Ustar and D). The camera's contiguous observations are fed one per clock
// into L lanes (the camera-lane schedule of compute_u, lane_schedules.hpp) in chunks of kSchurGatherChunk
// whose V*^-1 blocks are loaded first, then folded.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus schur_diagonal_blocks(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                                const T Ustar[MaxCameras * u_block(Cnp)], const T A[MaxObs * a_block(Cnp)],
                                const T B[MaxObs * kBBlock], const T Vinv[MaxPoints * kVBlock],
                                T D[MaxCameras * u_block(Cnp)]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr int kUpper = Cnp * (Cnp + 1) / 2;
SchurDiagCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T acc[L][kUpper];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    clear_lanes<T, kUpper, L>(acc);
    int lane = 0;
  SchurDiagChunks:
    for (int c0 = cam_ptr[j]; c0 < cam_ptr[j + 1]; c0 += kSchurGatherChunk) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=128
      const int len = hls_min(kSchurGatherChunk, cam_ptr[j + 1] - c0);
      T vbuf[kSchurGatherChunk][kVBlock];
    SchurDiagGather:
      for (int t = 0; t < len; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kSchurGatherChunk
#pragma HLS PIPELINE II=1
      SchurDiagGatherWords:
        for (int e = 0; e < kVBlock; ++e) vbuf[t][e] = Vinv[kVBlock * obs_point[c0 + t] + e];
      }
    SchurDiagTerms:
      for (int t = 0; t < len; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kSchurGatherChunk
#pragma HLS PIPELINE II=1
        const int o = c0 + t;
        T v[kUpper];
        schur_upper_term<T, Cnp>(A + a_block(Cnp) * o, B + kBBlock * o, vbuf[t], v);
        add_to_rotating_lanes<T, kUpper, L>(acc, v);  // observation t of the camera into class t mod L
        lane = (lane == L - 1) ? 0 : lane + 1;
      }
    }
    T upper[kUpper], sum[u_block(Cnp)];
  SchurDiagFold:
    for (int e = 0; e < kUpper; ++e) upper[e] = fold_rotating_lane_entry<T, kUpper, L>(acc, lane, e);
    unpack_upper<T, Cnp>(upper, sum);
  SchurDiagSubtract:
    for (int e = 0; e < u_block(Cnp); ++e) {
#pragma HLS PIPELINE II=1
      D[u_block(Cnp) * j + e] = Ustar[u_block(Cnp) * j + e] - sum[e];
    }
  }
  return SbaStatus::kOk;
}

// Schur-Jacobi preconditioner without the tiles: Minv_j = D_j^-1 with D_j of schur_diagonal_blocks, for
// cameras 0 .. m-1 of the arrays given (a range by offsetting cam_ptr, Ustar and Minv). Minv first receives
// D_j, then each block is replaced by its inverse via a local copy.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus schur_jacobi_matrix_free(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                                   const T Ustar[MaxCameras * u_block(Cnp)], const T A[MaxObs * a_block(Cnp)],
                                   const T B[MaxObs * kBBlock], const T Vinv[MaxPoints * kVBlock],
                                   T Minv[MaxCameras * u_block(Cnp)]) {
  const SbaStatus st =
      schur_diagonal_blocks<T, MaxCameras, MaxPoints, MaxObs, Cnp, Fpu>(m, cam_ptr, obs_point, Ustar, A, B, Vinv, Minv);
  if (st != SbaStatus::kOk) return st;
  bool ok = true;
MatFreeInvertBlocks:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T block[u_block(Cnp)];
  MatFreeCopyBlock:
    for (int e = 0; e < u_block(Cnp); ++e) block[e] = Minv[u_block(Cnp) * j + e];
    ok = invert_preconditioner_block<T, Cnp>(block, Minv + u_block(Cnp) * j) && ok;
  }
  return ok ? SbaStatus::kOk : SbaStatus::kSingular;
}

// Matrix-free PCG: Schur-Jacobi blocks from A, B and V*^-1 (into Minv), A and B put in point order (into
// ABp, kJBlock words per observation), then CG on S p = U* p - W (V*^-1 (W^T p)). point_cam: the camera of
// each point-ordered observation (obs_camera[point_obs[k]]); acc_work: 9m words.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int MaxIterations, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve_matrix_free(int m, int n, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                                const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                                const int point_cam[MaxObs], const T Ustar[MaxCameras * u_block(Cnp)],
                                const T A[MaxObs * a_block(Cnp)], const T B[MaxObs * kBBlock],
                                const T Vinv[MaxPoints * kVBlock], const T e[MaxCameras * Cnp], T tolerance,
                                int max_iterations, T delta_a[MaxCameras * Cnp], T Minv[MaxCameras * u_block(Cnp)],
                                T work[3 * Cnp * MaxCameras], T ABp[MaxObs * j_block(Cnp)],
                                T acc_work[Cnp * MaxCameras], PcgReport<T>* report, T model_tolerance = T(0)) {
  if (m < 0 || m > MaxCameras || n < 0 || n > MaxPoints || cam_ptr[m] > MaxObs || point_ptr[n] > MaxObs)
    return SbaStatus::kTooLarge;
  const SbaStatus pre =
      schur_jacobi_matrix_free<T, MaxCameras, MaxPoints, MaxObs, Cnp, Fpu>(m, cam_ptr, obs_point, Ustar, A, B, Vinv, Minv);
  if (pre != SbaStatus::kOk) return pre;
  matrix_free_point_order<T, MaxObs, Cnp>(point_ptr[n], point_obs, A, B, ABp);
  const MatrixFreeOperator<T, MaxCameras, MaxPoints, MaxObs, Cnp> op = {m, n, point_ptr, point_cam, Ustar, ABp, Vinv,
                                                                   acc_work};
  return pcg_iterate<T, Cnp * MaxCameras, MaxIterations, MatrixFreeOperator<T, MaxCameras, MaxPoints, MaxObs, Cnp>,
                     Cnp, Fpu>(Cnp * m, op, Minv, e, tolerance, max_iterations, delta_a, work, report,
                          model_tolerance);
}

}  // namespace sba
}  // namespace lmhls
