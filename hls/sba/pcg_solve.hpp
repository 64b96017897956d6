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
// Ceres SCHUR_JACOBI). Each is inverted once per solve by a 9x9 Cholesky factorisation (invert_spd).
// CG needs M symmetric positive definite, nothing more: a worse M costs iterations, not correctness. A
// tile that is positive definite in exact arithmetic can fail its Cholesky in the working precision: in
// float, S_jj = U*_j - sum_i W_ij V*_i^-1 W_ij^T subtracts two matrices that agree to about mu in the
// directions the points leave nearly free, each rounded to u |U|, so below mu of a few hundred u the tile's
// smallest curvatures are lost. Such a camera is preconditioned by its tile's diagonal instead
// (invert_preconditioner_block), each entry at least n u max_i d_i, the rounding level of an n = 9 pivot
// (below it a Cholesky pivot carries no information); whether S itself is positive definite along the
// directions CG takes is still decided by p.q.
//
// Products. q = S p from the upper-triangle tiles the S-tile engine writes (tile_product): tile (j, k),
// j < k, is read once and used twice, q_j += S_jk p_k and q_k += S_jk^T p_j (a diagonal tile once). The
// matrix-free form, S never formed, is matrix_free_product.hpp; both run the CG of pcg_iterate.
// Dot products run on L = adder-latency lanes (hls/common/accumulator.hpp inner_product).
//
// Working storage is passed in (`work`: r, p and q of 9m words each; z = M^-1 r shares q's storage, since
// q is dead once r is updated and z is dead once p is), so nothing is allocated; hardware keeps these three
// vectors on chip when they fit (pcg_cycle_model.hpp) and streams delta_a.
#pragma once

#include <limits>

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

// Inverse of a Cnp x Cnp symmetric positive definite block: A = L L^T (Cholesky, row by row), then the columns of
// A^-1 = L^-T L^-1 by a forward and a backward substitution of each unit vector. False for a non-positive
// or non-finite pivot (A not positive definite).
template <class T, int Cnp = kCnp>
inline bool invert_spd(const T a[u_block(Cnp)], T inv[u_block(Cnp)]) {
  T l[u_block(Cnp)];
  T d_inv[Cnp];
SpdFactorRows:
  for (int i = 0; i < Cnp; ++i) {
  SpdFactorCols:
    for (int j = 0; j <= i; ++j) {
      T s = a[Cnp * i + j];
    SpdFactorTerms:
      for (int k = 0; k < j; ++k) s -= l[Cnp * i + k] * l[Cnp * j + k];
      if (i == j) {
        if (!(s > T(0)) || !hls_isfinite(s)) return false;
        l[Cnp * i + i] = hls_sqrt(s);
        d_inv[i] = T(1) / l[Cnp * i + i];
      } else {
        l[Cnp * i + j] = s * d_inv[j];
      }
    }
  }
SpdInverseCols:
  for (int c = 0; c < Cnp; ++c) {
    T y[Cnp];
  SpdForward:
    for (int i = 0; i < Cnp; ++i) {
      T s = (i == c) ? T(1) : T(0);
    SpdForwardTerms:
      for (int k = 0; k < i; ++k) s -= l[Cnp * i + k] * y[k];
      y[i] = s * d_inv[i];
    }
  SpdBackward:
    for (int i = Cnp - 1; i >= 0; --i) {
      T s = y[i];
    SpdBackwardTerms:
      for (int k = i + 1; k < Cnp; ++k) s -= l[Cnp * k + i] * inv[Cnp * k + c];
      inv[Cnp * i + c] = s * d_inv[i];
    }
  }
  return true;
}

// One block of the preconditioner (header comment): inv = a^-1 when a's Cholesky succeeds, else the inverse of
// a's diagonal, each entry floored at kCnp u max_i a_ii. False only for a non-finite diagonal or one with no
// positive entry (no scale to precondition with).
template <class T, int Cnp = kCnp>
inline bool invert_preconditioner_block(const T a[u_block(Cnp)], T inv[u_block(Cnp)]) {
  if (invert_spd<T, Cnp>(a, inv)) return true;
  T dmax = T(0);
  bool finite = true;
PreconditionerDiagonalMax:
  for (int i = 0; i < Cnp; ++i) {
#pragma HLS UNROLL
    dmax = hls_max(dmax, a[(Cnp + 1) * i]);
    finite = finite && hls_isfinite(a[(Cnp + 1) * i]);
  }
  if (!finite || !(dmax > T(0))) return false;
  const T floor = T(Cnp) * std::numeric_limits<T>::epsilon() * dmax;
PreconditionerDiagonalInverse:
  for (int e = 0; e < u_block(Cnp); ++e) {
#pragma HLS UNROLL
    const T d = a[(Cnp + 1) * (e / Cnp)];
    inv[e] = (e % (Cnp + 1) == 0) ? T(1) / hls_max(d, floor) : T(0);
  }
  return true;
}

// Schur-Jacobi preconditioner from the engine's tiles: Minv_j = S_jj^-1, S_jj = tile diag_pair[j].
template <class T, int MaxCameras, int MaxPairs, int Cnp = kCnp>
SbaStatus schur_jacobi_from_tiles(int m, const int diag_pair[MaxCameras], const T S[MaxPairs * u_block(Cnp)],
                                  T Minv[MaxCameras * u_block(Cnp)]) {
  if (m < 0 || m > MaxCameras) return SbaStatus::kTooLarge;
  bool ok = true;
SchurJacobiTiles:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    ok = invert_preconditioner_block<T, Cnp>(S + u_block(Cnp) * diag_pair[j], Minv + u_block(Cnp) * j) && ok;
  }
  return ok ? SbaStatus::kOk : SbaStatus::kSingular;
}

// The three pieces of a tile's product, shared by tile_product and by host drivers that split the product
// between threads (each camera's q computed by one owner, in the same order, so the sums are the same).
// Row r of tile s against p_k: its term of q_j[r].
template <class T, int Cnp = kCnp>
inline T tile_row_sum(const T* s, int r, const T* pk) {
  T prod[Cnp];
TileRowTerms:
  for (int c = 0; c < Cnp; ++c) {
#pragma HLS UNROLL
    prod[c] = s[Cnp * r + c] * pk[c];
  }
  return tree_sum<T, Cnp>(prod);
}

// Row r of tile s times p_j[r]: its terms of the column sums (the transposed product's), which the tile
// product adds into rotating lanes, row r into the partial of class r mod L.
template <class T, int Cnp = kCnp>
inline void tile_column_terms(const T* s, int r, T pj_r, T terms[Cnp]) {
TileColumnTerms:
  for (int c = 0; c < Cnp; ++c) {
#pragma HLS UNROLL
    terms[c] = s[Cnp * r + c] * pj_r;
  }
}

// z_j = Minv_j r_j for every camera, one row of a block per clock (9 multipliers and an adder tree: the
// row unit of pcg_cycle_model.hpp; the 81 words of a block arrive at most 8 per clock anyway).
template <class T, int MaxCameras, int Cnp = kCnp>
inline void block_precondition(int m, const T Minv[MaxCameras * u_block(Cnp)], const T r[MaxCameras * Cnp],
                               T z[MaxCameras * Cnp]) {
PrecondCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    const T* b = Minv + u_block(Cnp) * j;
    const T* x = r + Cnp * j;
  PrecondRows:
    for (int i = 0; i < Cnp; ++i) {
#pragma HLS PIPELINE II=1
      z[Cnp * j + i] = tile_row_sum<T, Cnp>(b, i, x);
    }
  }
}

// q = S p from the upper-triangle tiles (pair order of the S-tile engine). Tile (j, k) adds S_jk p_k to q_j
// and, off the diagonal, S_jk^T p_j to q_k: two 9x9 matrix-vector products of the same 81 words, read once.
// Schedule (the row unit of pcg_cycle_model.hpp): one tile row per clock. Row r gives q_j[r] its 9-term
// sum S[r,:] . p_k (9 multipliers, adder tree) and adds S[r,c] p_j[r] to column sum c (9 multipliers). The
// column sums are loop-carried from row to row, so they are kept in L = adder-latency interleaved lanes
// (row r into lane r mod L) and folded into q_k when the tile ends. q_j[r] is revisited only by the next
// tile of row j, 9 clocks later (>= the adder latency).
template <class T, int MaxCameras, int MaxPairs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
inline void tile_product(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const T S[MaxPairs * u_block(Cnp)],
                         const T p[MaxCameras * Cnp], T q[MaxCameras * Cnp]) {
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
TileProductClear:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
  TileProductClearRows:
    for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
      q[Cnp * j + r] = T(0);
    }
  }
TileProductPairs:
  for (int t = 0; t < num_pairs; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxPairs
    const int j = pair_cam[2 * t], k = pair_cam[2 * t + 1];
    const T* s = S + u_block(Cnp) * t;
    const T* pk = p + Cnp * k;
    const T* pj = p + Cnp * j;
    T col[L][Cnp];
#pragma HLS ARRAY_PARTITION variable=col complete dim=0
    clear_lanes<T, Cnp, L>(col);
  TileProductRows:
    for (int r = 0; r < Cnp; ++r) {
#pragma HLS PIPELINE II=1
      T terms[Cnp];
#pragma HLS ARRAY_PARTITION variable=terms complete
      tile_column_terms<T, Cnp>(s, r, pj[r], terms);
      add_to_rotating_lanes<T, Cnp, L>(col, terms);  // row r into the lane of class r mod L
      q[Cnp * j + r] += tile_row_sum<T, Cnp>(s, r, pk);
    }
    if (j != k) {
    TileProductFold:
      for (int c = 0; c < Cnp; ++c) {
#pragma HLS PIPELINE II=1
        q[Cnp * k + c] += fold_rotating_lane_entry<T, Cnp, L>(col, Cnp % L, c);
      }
    }
  }
}

// The product of the tile form, as a callable the CG loop takes (a template argument, no virtual call).
template <class T, int MaxCameras, int MaxPairs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
struct TileOperator {
  int m, num_pairs;
  const int* pair_cam;
  const T* S;
  void operator()(const T* p, T* q) const {
    tile_product<T, MaxCameras, MaxPairs, Cnp, Fpu>(m, num_pairs, pair_cam, S, p, q);
  }
};

// The Schur-Jacobi preconditioner from its blocks in an array, as a callable (z = M^-1 r) the CG loop takes.
template <class T, int MaxCameras, int Cnp = kCnp>
struct BlockPreconditioner {
  int m;
  const T* Minv;
  void operator()(const T* r, T* z) const { block_precondition<T, MaxCameras, Cnp>(m, Minv, r, z); }
};

// The CG iteration on any product `op` (q = S p) and preconditioner `pre` (z = M^-1 r), dim = 9m unknowns;
// r, p and q are its working vectors (z shares q: it is formed after q's last use, r -= alpha q, and read
// before the next q = S p). pcg_iterate passes the blocks of an array; the PCG tops (pcg_solve_packed.hpp)
// their on-chip vectors, a product that streams the tiles and blocks streamed from the board's memory.
// Returns as pcg_iterate below.
template <class T, int MaxDim, int MaxIterations, class Op, class Pre, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_iterate_with(int dim, const Op& op, const Pre& pre, const T e[MaxDim], T tolerance, int max_iterations,
                           T delta_a[MaxDim], T r[MaxDim], T p[MaxDim], T q[MaxDim], PcgReport<T>* report,
                           T model_tolerance) {
  if (dim < 0 || dim > MaxDim || dim % Cnp != 0 || max_iterations < 0 || max_iterations > MaxIterations)
    return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  T* z = q;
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
  pre(r, z);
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
    pre(r, z);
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

// The CG iteration on any product `op` (q = S p) with the Schur-Jacobi blocks Minv, dim = 9m unknowns.
// @tparam MaxDim         9 x the largest camera count
// @tparam MaxIterations  largest max_iterations (trip-count bound of the CG loop)
// @param Minv            Schur-Jacobi blocks (9x9 per camera), from schur_jacobi_from_tiles or
//                        schur_jacobi_matrix_free (matrix_free_product.hpp)
// @param tolerance       forcing tolerance: stop once |r| <= tolerance |e|
// @param work            3 * dim words: r, p, q (z shares q)
// @param model_tolerance > 0: also stop on the model-decrease test above (0: residual test only)
// Returns kTooLarge (nothing written) for dim or max_iterations above the maxima, kSingular when a search
// direction has non-positive curvature, kNonFinite for a non-finite step; kOk otherwise, converged or not
// (an inexact Newton step after max_iterations is still a descent step for the LM loop).
template <class T, int MaxDim, int MaxIterations, class Op, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_iterate(int dim, const Op& op, const T Minv[MaxDim * Cnp], const T e[MaxDim], T tolerance,
                      int max_iterations, T delta_a[MaxDim], T work[3 * MaxDim], PcgReport<T>* report,
                      T model_tolerance = T(0)) {
  const BlockPreconditioner<T, MaxDim / Cnp, Cnp> pre = {dim / Cnp, Minv};
  return pcg_iterate_with<T, MaxDim, MaxIterations, Op, BlockPreconditioner<T, MaxDim / Cnp, Cnp>, Cnp, Fpu>(
      dim, op, pre, e, tolerance, max_iterations, delta_a, work, work + dim, work + 2 * dim, report, model_tolerance);
}

// PCG on the engine's tiles with the product `op` of those tiles (q = S p): Schur-Jacobi blocks from the
// diagonal tiles (into Minv), then CG. pcg_solve passes TileOperator; a host driver may pass an operator that
// computes the same sums another way (split between threads).
template <class T, int MaxCameras, int MaxPairs, int MaxIterations, class Op, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve_with(int m, int num_pairs, const int diag_pair[MaxCameras], const T S[MaxPairs * u_block(Cnp)],
                         const Op& op, const T e[MaxCameras * Cnp], T tolerance, int max_iterations,
                         T delta_a[MaxCameras * Cnp], T Minv[MaxCameras * u_block(Cnp)], T work[3 * Cnp * MaxCameras],
                         PcgReport<T>* report, T model_tolerance = T(0)) {
  if (m < 0 || m > MaxCameras || num_pairs < 0 || num_pairs > MaxPairs) return SbaStatus::kTooLarge;
  const SbaStatus pre = schur_jacobi_from_tiles<T, MaxCameras, MaxPairs, Cnp>(m, diag_pair, S, Minv);
  if (pre != SbaStatus::kOk) return pre;
  return pcg_iterate<T, Cnp * MaxCameras, MaxIterations, Op, Cnp, Fpu>(Cnp * m, op, Minv, e, tolerance, max_iterations,
                                                                  delta_a, work, report, model_tolerance);
}

// PCG on the engine's tiles: pcg_solve_with the tile product of tile_product.
template <class T, int MaxCameras, int MaxPairs, int MaxIterations, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const int diag_pair[MaxCameras],
                    const T S[MaxPairs * u_block(Cnp)], const T e[MaxCameras * Cnp], T tolerance, int max_iterations,
                    T delta_a[MaxCameras * Cnp], T Minv[MaxCameras * u_block(Cnp)], T work[3 * Cnp * MaxCameras],
                    PcgReport<T>* report, T model_tolerance = T(0)) {
  const TileOperator<T, MaxCameras, MaxPairs, Cnp, Fpu> op = {m, num_pairs, pair_cam, S};
  return pcg_solve_with<T, MaxCameras, MaxPairs, MaxIterations, TileOperator<T, MaxCameras, MaxPairs, Cnp, Fpu>, Cnp, Fpu>(
      m, num_pairs, diag_pair, S, op, e, tolerance, max_iterations, delta_a, Minv, work, report, model_tolerance);
}

}  // namespace sba
}  // namespace lmhls
