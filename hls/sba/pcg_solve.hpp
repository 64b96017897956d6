// Algorithm 1, line 12 as an inexact Newton step: preconditioned conjugate gradients on the reduced camera
// system S delta_a = e (Agarwal, Snavely, Seitz & Szeliski, "Bundle Adjustment in the Large", ECCV 2010,
// §4-5; the method of Ceres's ITERATIVE_SCHUR). Instead of factoring the 9m x 9m S (s_solve.hpp, (9m)^3/54
// clocks) CG touches S only through products q = S p, one pass over the tiles per iteration.
//
// CG with a preconditioner M (Hestenes & Stiefel; Saad, Iterative Methods, Alg. 9.1), x_0 = 0:
//   r = e, z = M^-1 r, p = z, rz = r.z
//   repeat:  q = S p,  alpha = rz / p.q,  x += alpha p,  r -= alpha q
//            stop when |r| <= tolerance |e| (forcing tolerance on the relative residual) or after
//            max_iterations;  z = M^-1 r,  beta = r.z_new / rz,  p = z + beta p.
// Optionally also the truncated-Newton test of Nash & Sofer (Ceres's ITERATIVE_SCHUR with forcing eta):
// stop once i (Q_{i-1} - Q_i) / |Q_i| <= model_tolerance for the quadratic model Q(x) = x^T S x / 2 - e^T x.
// With r = e - S x, Q(x) = -x.(e + r) / 2 (x^T S x = x.e - x.r), two dot products per iteration. The
// recurrence Q_i = Q_{i-1} - alpha rz / 2 (exact for exactly conjugate directions) is not used: in long
// solves the directions lose conjugacy in rounding and the recurrence's Q is no longer that of x.
// Residual replacement: the recurrence r -= alpha q drifts from e - S x by rounding, so every
// kPcgResidualResetPeriod = 10 iterations r is recomputed as e - S x (one extra product; Ceres's
// ConjugateGradientsSolver does the same with its residual_reset_period of 10, and computes Q from x and r
// as here), so the residual test and Q are those of the iterate returned.
// p.q <= 0 means S is not positive definite (p is a direction of non-positive curvature): kSingular, as
// s_solve reports a non-positive pivot, so the LM loop rejects the step and damps more.
//
// Preconditioner: Schur-Jacobi, M = blockdiag(S_jj), the 9x9 diagonal tiles of S (Agarwal et al. §5.2;
// Ceres SCHUR_JACOBI). Each is inverted once per solve by a 9x9 Cholesky factorisation (invert_spd9).
//
// Products. Two forms of q = S p:
// - tile_product: from the upper-triangle tiles the S-tile engine writes; tile (j, k), j < k, is read once
//   and used twice, q_j += S_jk p_k and q_k += S_jk^T p_j (a diagonal tile once).
// - matrix_free_product: S p = U* p - W (V*^-1 (W^T p)) from the per-observation W blocks, for problems whose
//   S does not fit memory or whose steps need few CG iterations (Agarwal et al. §4, "implicit-schur"), with
//   W put in point order once per solve so that each product reads it once, as one stream: per point
//   t_i = V*_i^-1 sum_j W_ij^T p_j, and at once q_j -= W_ij t_i over the same blocks; then q_j += U*_j p_j.
//   Its Schur-Jacobi blocks come from schur_diagonal_blocks: S_jj = U*_j - sum_i Y_ij W_ij^T.
// Dot products run on L = adder-latency lanes (hls/common/accumulator.hpp inner_product).
//
// Working storage is passed in (`work`: r, p and q of 9m words each; z = M^-1 r shares q's storage, since
// q is dead once r is updated and z is dead once p is; for the matrix-free form W in point order, 27 words per
// observation, and 9m words of camera sums), so
// nothing is allocated; hardware keeps these three vectors on chip when they fit (pcg_cycle_model.hpp) and
// streams delta_a.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Every this many CG iterations the residual is recomputed from x (r = e - S x): one product more.
constexpr int kPcgResidualResetPeriod = 10;

// Products q = S p of a solve of `iterations` CG iterations, the residual replacements included.
inline long pcg_products(long iterations) { return iterations + iterations / kPcgResidualResetPeriod; }

// What one solve did.
template <class T>
struct PcgReport {
  int iterations;          // CG iterations run (products: pcg_products(iterations))
  T relative_residual;     // |e - S delta_a| / |e| by the recurrence (exact at each reset), at the end
  bool converged;          // relative_residual <= tolerance, or the model-decrease test passed
};

// Inverse of a 9x9 symmetric positive definite block: A = L L^T (Cholesky, row by row), then the columns of
// A^-1 = L^-T L^-1 by a forward and a backward substitution of each unit vector. False for a non-positive
// or non-finite pivot (A not positive definite).
template <class T>
inline bool invert_spd9(const T a[kUBlock], T inv[kUBlock]) {
  T l[kUBlock];
  T d_inv[kCnp];
Spd9FactorRows:
  for (int i = 0; i < kCnp; ++i) {
  Spd9FactorCols:
    for (int j = 0; j <= i; ++j) {
      T s = a[kCnp * i + j];
    Spd9FactorTerms:
      for (int k = 0; k < j; ++k) s -= l[kCnp * i + k] * l[kCnp * j + k];
      if (i == j) {
        if (!(s > T(0)) || !hls_isfinite(s)) return false;
        l[kCnp * i + i] = hls_sqrt(s);
        d_inv[i] = T(1) / l[kCnp * i + i];
      } else {
        l[kCnp * i + j] = s * d_inv[j];
      }
    }
  }
Spd9InverseCols:
  for (int c = 0; c < kCnp; ++c) {
    T y[kCnp];
  Spd9Forward:
    for (int i = 0; i < kCnp; ++i) {
      T s = (i == c) ? T(1) : T(0);
    Spd9ForwardTerms:
      for (int k = 0; k < i; ++k) s -= l[kCnp * i + k] * y[k];
      y[i] = s * d_inv[i];
    }
  Spd9Backward:
    for (int i = kCnp - 1; i >= 0; --i) {
      T s = y[i];
    Spd9BackwardTerms:
      for (int k = i + 1; k < kCnp; ++k) s -= l[kCnp * k + i] * inv[kCnp * k + c];
      inv[kCnp * i + c] = s * d_inv[i];
    }
  }
  return true;
}

// Schur-Jacobi preconditioner from the engine's tiles: Minv_j = S_jj^-1, S_jj = tile diag_pair[j].
template <class T, int MaxCameras, int MaxPairs>
SbaStatus schur_jacobi_from_tiles(int m, const int diag_pair[MaxCameras], const T S[MaxPairs * kUBlock],
                                  T Minv[MaxCameras * kUBlock]) {
  if (m < 0 || m > MaxCameras) return SbaStatus::kTooLarge;
  bool ok = true;
SchurJacobiTiles:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    ok = invert_spd9(S + kUBlock * diag_pair[j], Minv + kUBlock * j) && ok;
  }
  return ok ? SbaStatus::kOk : SbaStatus::kSingular;
}

// Diagonal blocks of S without the tiles: D_j = U*_j - sum_{o in camera j} Y_o W_o^T (9x9), the camera's
// contiguous observations fed one per clock into L lanes and folded, as compute_u (normal_blocks.hpp).
template <class T, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus schur_diagonal_blocks(int m, const int cam_ptr[MaxCameras + 1], const T Ustar[MaxCameras * kUBlock],
                                const T Y[MaxObs * kWBlock], const T W[MaxObs * kWBlock],
                                T D[MaxCameras * kUBlock]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
SchurDiagCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T acc[L][kUBlock];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  SchurDiagClear:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    SchurDiagClearCells:
      for (int e = 0; e < kUBlock; ++e) acc[l][e] = T(0);
    }
    int lane = 0;
  SchurDiagTerms:
    for (int o = cam_ptr[j]; o < cam_ptr[j + 1]; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=acc inter distance=L true
      const T* y = Y + kWBlock * o;
      const T* w = W + kWBlock * o;
    SchurDiagRows:
      for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
      SchurDiagCols:
        for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
          acc[lane][kCnp * r + c] += y[3 * r] * w[3 * c] + y[3 * r + 1] * w[3 * c + 1] + y[3 * r + 2] * w[3 * c + 2];
        }
      }
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
  SchurDiagFold:
    for (int e = 0; e < kUBlock; ++e) {
#pragma HLS PIPELINE II=1
      T v[L];
    SchurDiagFoldLanes:
      for (int l = 0; l < L; ++l) v[l] = acc[l][e];
      D[kUBlock * j + e] = Ustar[kUBlock * j + e] - tree_reduce<T, L>(v);
    }
  }
  return SbaStatus::kOk;
}

// z_j = Minv_j r_j for every camera, one row of a block per clock (9 multipliers and an adder tree: the
// row unit of pcg_cycle_model.hpp; the 81 words of a block arrive at most 8 per clock anyway).
template <class T, int MaxCameras>
inline void block_precondition(int m, const T Minv[MaxCameras * kUBlock], const T r[MaxCameras * kCnp],
                               T z[MaxCameras * kCnp]) {
PrecondCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    const T* b = Minv + kUBlock * j;
    const T* x = r + kCnp * j;
  PrecondRows:
    for (int i = 0; i < kCnp; ++i) {
#pragma HLS PIPELINE II=1
      T prod[kCnp];
    PrecondCols:
      for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
        prod[c] = b[kCnp * i + c] * x[c];
      }
      z[kCnp * j + i] = tree_sum9(prod);
    }
  }
}

// The three pieces of a tile's product, shared by tile_product and by host drivers that split the product
// between threads (each camera's q computed by one owner, in the same order, so the sums are the same).
// Row r of tile s against p_k: its term of q_j[r].
template <class T>
inline T tile_row_sum(const T* s, int r, const T* pk) {
  T prod[kCnp];
TileRowTerms:
  for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
    prod[c] = s[kCnp * r + c] * pk[c];
  }
  return tree_sum9(prod);
}

// Row r of tile s times p_j[r], added to one lane of the column sums (the transposed product's terms).
template <class T>
inline void tile_column_terms(const T* s, int r, T pj_r, T lane[kCnp]) {
TileColumnTerms:
  for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
    lane[c] += s[kCnp * r + c] * pj_r;
  }
}

// Column c of the L lanes folded: the tile's term of q_k[c].
template <class T, int L>
inline T tile_column_fold(const T col[L][kCnp], int c) {
  T v[L];
TileColumnFoldLanes:
  for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    v[l] = col[l][c];
  }
  return tree_reduce<T, L>(v);
}

// q = S p from the upper-triangle tiles (pair order of the S-tile engine). Tile (j, k) adds S_jk p_k to q_j
// and, off the diagonal, S_jk^T p_j to q_k: two 9x9 matrix-vector products of the same 81 words, read once.
// Schedule (the row unit of pcg_cycle_model.hpp): one tile row per clock. Row r gives q_j[r] its 9-term
// sum S[r,:] . p_k (9 multipliers, adder tree) and adds S[r,c] p_j[r] to column sum c (9 multipliers). The
// column sums are loop-carried from row to row, so they are kept in L = adder-latency interleaved lanes
// (row r into lane r mod L) and folded into q_k when the tile ends. q_j[r] is revisited only by the next
// tile of row j, 9 clocks later (>= the adder latency).
template <class T, int MaxCameras, int MaxPairs, class Fpu = Kintex7Fpu200<T>>
inline void tile_product(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const T S[MaxPairs * kUBlock],
                         const T p[MaxCameras * kCnp], T q[MaxCameras * kCnp]) {
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
TileProductClear:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
  TileProductClearRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
      q[kCnp * j + r] = T(0);
    }
  }
TileProductPairs:
  for (int t = 0; t < num_pairs; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxPairs
    const int j = pair_cam[2 * t], k = pair_cam[2 * t + 1];
    const T* s = S + kUBlock * t;
    const T* pk = p + kCnp * k;
    const T* pj = p + kCnp * j;
    T col[L][kCnp];
#pragma HLS ARRAY_PARTITION variable=col complete dim=0
  TileProductClearLanes:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    TileProductClearCols:
      for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
        col[l][c] = T(0);
      }
    }
  TileProductRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=col inter distance=L true
      tile_column_terms<T>(s, r, pj[r], col[r % L]);
      q[kCnp * j + r] += tile_row_sum<T>(s, r, pk);
    }
    if (j != k) {
    TileProductFold:
      for (int c = 0; c < kCnp; ++c) {
#pragma HLS PIPELINE II=1
        q[kCnp * k + c] += tile_column_fold<T, L>(col, c);
      }
    }
  }
}

// W's blocks in point order for the matrix-free product: Wp_k = W_{point_obs[k]}, k = 0 .. nnz-1 (a range by
// offsetting point_obs and Wp), once per solve: the products then read W as one stream.
template <class T, int MaxObs>
inline void matrix_free_point_order(int nnz, const int point_obs[MaxObs], const T W[MaxObs * kWBlock],
                                    T Wp[MaxObs * kWBlock]) {
MatFreeReorder:
  for (int k = 0; k < nnz; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    const T* w = W + kWBlock * point_obs[k];
  MatFreeReorderWords:
    for (int e = 0; e < kWBlock; ++e) Wp[kWBlock * k + e] = w[e];
  }
}

// The point pass of the matrix-free product, W read once: for each point i of 0 .. n-1 (a range by
// offsetting point_ptr and Vinv; Wp and point_cam, the camera of each point-ordered block, are indexed by
// position absolutely)
//   t_i = V*_i^-1 sum_k Wp_k^T p_{cam k},  then  acc_{cam k} -= Wp_k t_i  over the same blocks,
// where a camera-by-camera pass would read every block a second time. acc (9 per camera) is accumulated
// into: its caller zeroes it, and q = U* p + acc (matrix_free_product).
// Schedule: the k loop carries s (and a camera's acc entry when consecutive blocks share a camera), so in
// hardware it runs at II = the adder latency per block unless points are interleaved on lanes as
// lane_schedules.hpp's point groups do; that schedule is not built (the product has no cycle model).
template <class T, int MaxCameras, int MaxPoints, int MaxObs>
inline void matrix_free_point_pass(int n, const int point_ptr[MaxPoints + 1], const int point_cam[MaxObs],
                                   const T Wp[MaxObs * kWBlock], const T Vinv[MaxPoints * kVBlock],
                                   const T p[MaxCameras * kCnp], T acc[MaxCameras * kCnp]) {
MatFreePoints:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T s0 = T(0), s1 = T(0), s2 = T(0);
  MatFreeGather:
    for (int k = point_ptr[i]; k < point_ptr[i + 1]; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
      const T* w = Wp + kWBlock * k;
      const T* pj = p + kCnp * point_cam[k];
      // W_ij^T p_j by three 9-input adder trees, then one add per component into the point's sums: the
      // loop carries one addition per block (not nine), in hardware and on a CPU alike.
      T c0[kCnp], c1[kCnp], c2[kCnp];
    MatFreeGatherRows:
      for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
        c0[r] = w[kPnp * r] * pj[r];
        c1[r] = w[kPnp * r + 1] * pj[r];
        c2[r] = w[kPnp * r + 2] * pj[r];
      }
      s0 += tree_sum9(c0);
      s1 += tree_sum9(c1);
      s2 += tree_sum9(c2);
    }
    const T* vi = Vinv + kVBlock * i;
    const T t0 = vi[0] * s0 + vi[1] * s1 + vi[2] * s2;
    const T t1 = vi[3] * s0 + vi[4] * s1 + vi[5] * s2;
    const T t2 = vi[6] * s0 + vi[7] * s1 + vi[8] * s2;
  MatFreeScatter:
    for (int k = point_ptr[i]; k < point_ptr[i + 1]; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
      const T* w = Wp + kWBlock * k;
      T* aj = acc + kCnp * point_cam[k];
    MatFreeScatterRows:
      for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
        aj[r] -= w[kPnp * r] * t0 + w[kPnp * r + 1] * t1 + w[kPnp * r + 2] * t2;
      }
    }
  }
}

// q_j = U*_j p_j + acc_j for cameras 0 .. m-1 (a range by offsetting Ustar, p, acc and q).
template <class T, int MaxCameras>
inline void matrix_free_camera_pass(int m, const T Ustar[MaxCameras * kUBlock], const T p[MaxCameras * kCnp],
                                    const T acc[MaxCameras * kCnp], T q[MaxCameras * kCnp]) {
MatFreeCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    const T* u = Ustar + kUBlock * j;
    const T* pj = p + kCnp * j;
  MatFreeURows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS PIPELINE II=1
      T prod[kCnp];
    MatFreeUCols:
      for (int c = 0; c < kCnp; ++c) prod[c] = u[kCnp * r + c] * pj[c];
      q[kCnp * j + r] = tree_sum9(prod) + acc[kCnp * j + r];
    }
  }
}

// q = U* p - W (V*^-1 (W^T p)) without forming S, from W in point order (matrix_free_point_order) and the
// camera of each of its blocks: the point pass into acc (9m words of working storage), then the cameras.
template <class T, int MaxCameras, int MaxPoints, int MaxObs>
inline void matrix_free_product(int m, int n, const int point_ptr[MaxPoints + 1], const int point_cam[MaxObs],
                                const T Ustar[MaxCameras * kUBlock], const T Wp[MaxObs * kWBlock],
                                const T Vinv[MaxPoints * kVBlock], const T p[MaxCameras * kCnp],
                                T acc[MaxCameras * kCnp], T q[MaxCameras * kCnp]) {
MatFreeClear:
  for (int i = 0; i < kCnp * m; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=kCnp*MaxCameras
#pragma HLS PIPELINE II=1
    acc[i] = T(0);
  }
  matrix_free_point_pass<T, MaxCameras, MaxPoints, MaxObs>(n, point_ptr, point_cam, Wp, Vinv, p, acc);
  matrix_free_camera_pass<T, MaxCameras>(m, Ustar, p, acc, q);
}

// The product of the tile form, as a callable the CG loop takes (a template argument, no virtual call).
template <class T, int MaxCameras, int MaxPairs, class Fpu = Kintex7Fpu200<T>>
struct TileOperator {
  int m, num_pairs;
  const int* pair_cam;
  const T* S;
  void operator()(const T* p, T* q) const {
    tile_product<T, MaxCameras, MaxPairs, Fpu>(m, num_pairs, pair_cam, S, p, q);
  }
};

template <class T, int MaxCameras, int MaxPoints, int MaxObs>
struct MatrixFreeOperator {
  int m, n;
  const int *point_ptr, *point_cam;
  const T *Ustar, *Wp, *Vinv;
  T* acc;  // 9m words of working storage
  void operator()(const T* p, T* q) const {
    matrix_free_product<T, MaxCameras, MaxPoints, MaxObs>(m, n, point_ptr, point_cam, Ustar, Wp, Vinv, p, acc, q);
  }
};

// The CG iteration on any product `op` (q = S p), dim = 9m unknowns.
// @tparam MaxDim         9 x the largest camera count
// @tparam MaxIterations  largest max_iterations (trip-count bound of the CG loop)
// @param Minv            Schur-Jacobi blocks (9x9 per camera), from schur_jacobi_from_tiles or the
//                        inverse of schur_diagonal_blocks
// @param tolerance       forcing tolerance: stop once |r| <= tolerance |e|
// @param work            3 * dim words: r, p, q (z shares q)
// @param model_tolerance > 0: also stop on the model-decrease test above (0: residual test only)
// Returns kTooLarge (nothing written) for dim or max_iterations above the maxima, kSingular when a search
// direction has non-positive curvature, kNonFinite for a non-finite step; kOk otherwise, converged or not
// (an inexact Newton step after max_iterations is still a descent step for the LM loop).
template <class T, int MaxDim, int MaxIterations, class Op, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_iterate(int dim, const Op& op, const T Minv[MaxDim * kCnp], const T e[MaxDim], T tolerance,
                      int max_iterations, T delta_a[MaxDim], T work[3 * MaxDim], PcgReport<T>* report,
                      T model_tolerance = T(0)) {
  if (dim < 0 || dim > MaxDim || dim % kCnp != 0 || max_iterations < 0 || max_iterations > MaxIterations)
    return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  const int m = dim / kCnp;
  T* r = work;
  T* p = work + dim;
  T* q = work + 2 * dim;
  T* z = q;  // z = M^-1 r is formed after q's last use (r -= alpha q) and read before the next q = S p
PcgInit:
  for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=MaxDim
#pragma HLS PIPELINE II=1
    delta_a[i] = T(0);
    r[i] = e[i];
  }
  const T e_norm = hls_sqrt(inner_product<T, MaxDim, L>(e, e, dim));
  report->iterations = 0;
  report->relative_residual = T(0);
  report->converged = true;
  if (!(e_norm > T(0))) return hls_isfinite(e_norm) ? SbaStatus::kOk : SbaStatus::kNonFinite;
  report->relative_residual = T(1);
  report->converged = false;
  block_precondition<T, MaxDim / kCnp>(m, Minv, r, z);
PcgFirstDirection:
  for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=MaxDim
#pragma HLS PIPELINE II=1
    p[i] = z[i];
  }
  T rz = inner_product<T, MaxDim, L>(r, z, dim);
  T model = T(0);
PcgIterations:
  for (int it = 0; it < max_iterations; ++it) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxIterations
    op(p, q);
    const T pq = inner_product<T, MaxDim, L>(p, q, dim);
    if (!hls_isfinite(pq)) return SbaStatus::kNonFinite;
    if (!(pq > T(0))) return SbaStatus::kSingular;
    const T alpha = rz / pq;
    const bool reset = (it + 1) % kPcgResidualResetPeriod == 0;
  PcgUpdate:
    for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=MaxDim
#pragma HLS PIPELINE II=1
      delta_a[i] += alpha * p[i];
      if (!reset) r[i] -= alpha * q[i];
    }
    if (reset) {
      op(delta_a, q);
    PcgResidualReset:
      for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=MaxDim
#pragma HLS PIPELINE II=1
        r[i] = e[i] - q[i];
      }
    }
    report->iterations = it + 1;
    const T r_norm = hls_sqrt(inner_product<T, MaxDim, L>(r, r, dim));
    report->relative_residual = r_norm / e_norm;
    if (!hls_isfinite(r_norm)) return SbaStatus::kNonFinite;
    const T model_new = T(-0.5) * (inner_product<T, MaxDim, L>(delta_a, e, dim) +
                                   inner_product<T, MaxDim, L>(delta_a, r, dim));
    const T decrease = model - model_new;
    model = model_new;
    const bool model_done = model_tolerance > T(0) && T(it + 1) * decrease <= model_tolerance * (-model);
    if (r_norm <= tolerance * e_norm || model_done) {
      report->converged = true;
      break;
    }
    block_precondition<T, MaxDim / kCnp>(m, Minv, r, z);
    const T rz_new = inner_product<T, MaxDim, L>(r, z, dim);
    const T beta = rz_new / rz;
    rz = rz_new;
  PcgDirection:
    for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=MaxDim
#pragma HLS PIPELINE II=1
      p[i] = z[i] + beta * p[i];
    }
  }
  return SbaStatus::kOk;
}

// PCG on the engine's tiles with the product `op` of those tiles (q = S p): Schur-Jacobi blocks from the
// diagonal tiles (into Minv), then CG. pcg_solve passes TileOperator; a host driver may pass an operator that
// computes the same sums another way (split between threads).
template <class T, int MaxCameras, int MaxPairs, int MaxIterations, class Op, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve_with(int m, int num_pairs, const int diag_pair[MaxCameras], const T S[MaxPairs * kUBlock],
                         const Op& op, const T e[MaxCameras * kCnp], T tolerance, int max_iterations,
                         T delta_a[MaxCameras * kCnp], T Minv[MaxCameras * kUBlock], T work[3 * kCnp * MaxCameras],
                         PcgReport<T>* report, T model_tolerance = T(0)) {
  if (m < 0 || m > MaxCameras || num_pairs < 0 || num_pairs > MaxPairs) return SbaStatus::kTooLarge;
  const SbaStatus pre = schur_jacobi_from_tiles<T, MaxCameras, MaxPairs>(m, diag_pair, S, Minv);
  if (pre != SbaStatus::kOk) return pre;
  return pcg_iterate<T, kCnp * MaxCameras, MaxIterations, Op, Fpu>(kCnp * m, op, Minv, e, tolerance, max_iterations,
                                                                  delta_a, work, report, model_tolerance);
}

// PCG on the engine's tiles: pcg_solve_with the tile product of tile_product.
template <class T, int MaxCameras, int MaxPairs, int MaxIterations, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const int diag_pair[MaxCameras],
                    const T S[MaxPairs * kUBlock], const T e[MaxCameras * kCnp], T tolerance, int max_iterations,
                    T delta_a[MaxCameras * kCnp], T Minv[MaxCameras * kUBlock], T work[3 * kCnp * MaxCameras],
                    PcgReport<T>* report, T model_tolerance = T(0)) {
  const TileOperator<T, MaxCameras, MaxPairs, Fpu> op = {m, num_pairs, pair_cam, S};
  return pcg_solve_with<T, MaxCameras, MaxPairs, MaxIterations, TileOperator<T, MaxCameras, MaxPairs, Fpu>, Fpu>(
      m, num_pairs, diag_pair, S, op, e, tolerance, max_iterations, delta_a, Minv, work, report, model_tolerance);
}

// Schur-Jacobi preconditioner without the tiles: Minv_j = D_j^-1 with D_j of schur_diagonal_blocks, for
// cameras 0 .. m-1 of the arrays given (a range of cameras by offsetting cam_ptr, Ustar and Minv). Minv first
// receives D_j, then each block is replaced by its inverse via a local copy.
template <class T, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus schur_jacobi_matrix_free(int m, const int cam_ptr[MaxCameras + 1], const T Ustar[MaxCameras * kUBlock],
                                   const T Y[MaxObs * kWBlock], const T W[MaxObs * kWBlock],
                                   T Minv[MaxCameras * kUBlock]) {
  const SbaStatus st = schur_diagonal_blocks<T, MaxCameras, MaxObs, Fpu>(m, cam_ptr, Ustar, Y, W, Minv);
  if (st != SbaStatus::kOk) return st;
  bool ok = true;
MatFreeInvertBlocks:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T block[kUBlock];
  MatFreeCopyBlock:
    for (int e2 = 0; e2 < kUBlock; ++e2) block[e2] = Minv[kUBlock * j + e2];
    ok = invert_spd9(block, Minv + kUBlock * j) && ok;
  }
  return ok ? SbaStatus::kOk : SbaStatus::kSingular;
}

// Matrix-free PCG: Schur-Jacobi blocks from schur_diagonal_blocks (into Minv), W put in point order (into
// Wp, 27 words per observation), then CG on S p = U* p - W (V*^-1 (W^T p)). point_cam: the camera of each
// point-ordered observation (obs_camera[point_obs[k]]); acc_work: 9m words.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int MaxIterations, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve_matrix_free(int m, int n, const int cam_ptr[MaxCameras + 1], const int point_ptr[MaxPoints + 1],
                                const int point_obs[MaxObs], const int point_cam[MaxObs],
                                const T Ustar[MaxCameras * kUBlock], const T Y[MaxObs * kWBlock],
                                const T W[MaxObs * kWBlock], const T Vinv[MaxPoints * kVBlock],
                                const T e[MaxCameras * kCnp], T tolerance, int max_iterations,
                                T delta_a[MaxCameras * kCnp], T Minv[MaxCameras * kUBlock],
                                T work[3 * kCnp * MaxCameras], T Wp[MaxObs * kWBlock], T acc_work[kCnp * MaxCameras],
                                PcgReport<T>* report, T model_tolerance = T(0)) {
  if (m < 0 || m > MaxCameras || n < 0 || n > MaxPoints || cam_ptr[m] > MaxObs || point_ptr[n] > MaxObs)
    return SbaStatus::kTooLarge;
  const SbaStatus pre = schur_jacobi_matrix_free<T, MaxCameras, MaxObs, Fpu>(m, cam_ptr, Ustar, Y, W, Minv);
  if (pre != SbaStatus::kOk) return pre;
  matrix_free_point_order<T, MaxObs>(point_ptr[n], point_obs, W, Wp);
  const MatrixFreeOperator<T, MaxCameras, MaxPoints, MaxObs> op = {m, n, point_ptr, point_cam, Ustar, Wp, Vinv,
                                                                   acc_work};
  return pcg_iterate<T, kCnp * MaxCameras, MaxIterations, MatrixFreeOperator<T, MaxCameras, MaxPoints, MaxObs>,
                     Fpu>(kCnp * m, op, Minv, e, tolerance, max_iterations, delta_a, work, report,
                          model_tolerance);
}

}  // namespace sba
}  // namespace lmhls
