// Solve of the reduced camera system S delta_a = e (Algorithm 1, line 12) from the S-tile engine's
// upper-triangle C x C tiles (C = 9 for BAL cameras, 14 for the OpenCV models).
//   dense:  S scattered into a dense Cm x Cm matrix (upper triangle) and factored by Eigen's blocked
//           Cholesky (LLT, in place, no allocation after setup) -- the role MAGMA plays in the seed (§3.6).
//   sparse: S kept in a compressed-column matrix whose pattern (the pair list) is fixed, analysed once
//           (CHOLMOD's fill-reducing ordering and supernodal symbolic factorisation) and refactored
//           numerically every iteration by CHOLMOD's supernodal LLT (what Ceres's SPARSE_SCHUR uses).
//           CHOLMOD factors in double: float runs convert S and e to double and the step back.
//   pcg:    preconditioned conjugate gradients on the tiles (hls/sba/pcg_solve.hpp in C-simulation,
//           Schur-Jacobi preconditioner, forcing tolerance on the relative residual): the inexact Newton
//           step of Agarwal et al. 2010 / Ceres's ITERATIVE_SCHUR, no factorisation and no fill-in.
//   matrix-free: the same PCG without S (Agarwal et al.'s implicit Schur complement, Ceres's default
//           ITERATIVE_SCHUR): each product is S p = U* p - W (V*^-1 (W^T p)) from the Jacobian blocks A and B
//           (W^T p = B^T (A p), W t = A^T (B t); hls/sba/matrix_free_product.hpp), read once per product in
//           point order, and the Schur-Jacobi blocks U*_j - sum A^T B V*^-1 B^T A per camera. W and Y are
//           never formed, nor S and its term lists: 48 multiply-adds and 24 words per observation per
//           product instead of 162 per tile (S costs 243 per term to form), so it wins when a step needs
//           few CG iterations (large damping, long tracks) and always in memory.
//   kernel: the dense Cholesky HLS kernel hls/sba/s_solve.hpp in C-simulation (the step the cycle model
//           counts), up to 1024 cameras; slower in C-simulation than Eigen's blocked LLT.
//
// Over free parameters (free_parameters.hpp: camera parameters shared between images or held) the solve is
// over theta instead of the per-image vectors: the sparse one, or with kMatrixFree the matrix-free PCG.
//
// Derivation. With a = P theta + a_fixed the Jacobian of the residuals is J_a P for the cameras and J_b for
// the points, so the damped normal equations in (theta, b) are
//   [P^T U* P    P^T W] [d_theta]   [P^T eps_a]
//   [W^T P       V*   ] [d_b    ] = [eps_b    ].
// Eliminating the points as Algorithm 1 does, the point block and W are unchanged and only multiplied by P,
// so the reduced system is the per-image one mapped by P:
//   (P^T S P) d_theta = P^T e,   S = U* - W V*^-1 W^T,  e = eps_a - W V*^-1 eps_b,
// and back substitution takes d_a = P d_theta. The S tiles and e the kernels compute for the per-image
// problem are therefore exactly what this solve needs; only the assembly differs.
//
// Damping. augment_blocks damps each camera's U_j by mu D_j, D_j its clamped diagonal. Each row of P is
// zero or one unit vector, so P^T D P is diagonal and its entry for a free parameter is the sum of the D
// entries of its copies, i.e. the diagonal of P^T U P = J_theta^T J_theta (unless a clamp is active): the
// damping Ceres applies to the problem in theta.
//
// Assembly. Tile (j, k), j <= k, adds S_jk[r][c] at (index[9j + r], index[9k + c]) and, for j < k, its
// transpose; held parameters (-1) drop out. Two images sharing a focal length put their pair's f-f entry
// in twice, S_jk + S_jk^T, as P^T S P requires. Only the upper triangle is kept and factored by CHOLMOD's
// supernodal LLT, the pattern analysed once: the sparse path below with P in its assembly (P = identity
// without free parameters).
//
// Matrix-free over theta. The product is (P^T S P) p = P^T (S (P p)): copy p to the images' vectors, the
// per-image matrix-free product, sum the copies back. The preconditioner is block-Jacobi on P^T S P over
// the groups of free_blocks (parameters copied by the same images: an image's own pose, one camera's
// shared intrinsics), i.e. Ceres's SCHUR_JACOBI when its parameter blocks are those groups. A group of one
// image is that image's Schur-Jacobi block S_jj at the copies. A shared group's block also holds the tiles
// between its images: with t_i(a) the sum over point i's observations of the rows of W_ij that copy a,
//   block[a][b] = sum_j U*_j[copies of a, b] - sum_i t_i(a)^T V*_i^-1 t_i(b),
// one pass over the points. Each block is a principal submatrix of the SPD P^T S P, so SPD. With the
// identity map the groups are the cameras and this is Schur-Jacobi. pcg_iterate works on C-word blocks (C
// the camera's parameters), so theta is laid out one group (at most C parameters) per block of C, the unused places padding with an
// identity block in the product and the preconditioner: they start at 0, have a 0 right-hand side and stay
// 0, so CG on the padded system is CG on P^T S P.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hls/sba/sba_layout.hpp"
#include "host/ba/free_parameters.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {

// kAuto chooses by a cost model of the layout and, matrix-free, by the CG iterations it sees
// (auto_solver.hpp); tiles_required (the S tiles run on a shipped top) keeps it from the matrix-free solve.
enum class SolverKind { kDense, kSparse, kAuto, kKernel, kPcg, kMatrixFree };

// "dense" | "sparse" | "auto" | "kernel" | "pcg" | "matrix-free", else UserError(kUsage)
SolverKind parse_solver(const std::string& name);
// The concrete solver kAuto starts with on this layout (its pairs and their term counts are enough: term
// lists may be absent).
SolverKind resolve_solver(SolverKind kind, const Visibility& vis, bool tiles_required = false);
// Why kAuto starts with what it does on this layout (one sentence, for the log and the JSON); for an explicit
// kind, "requested".
std::string solver_reason(SolverKind kind, const Visibility& vis, bool tiles_required = false);
const char* solver_name(SolverKind kind);
// Whether the solver reads the S tiles (all but matrix-free): the S-tile engine and its term lists are
// needed only then.
bool solver_uses_tiles(SolverKind kind);

// PCG settings (kPcg and kMatrixFree).
struct PcgSettings {
  // Forcing tolerance on the relative residual: stop once |e - S delta_a| <= tolerance |e|.
  double tolerance = 1e-3;
  int max_iterations = 500;  // Ceres's default max_linear_solver_iterations
  // > 0: also stop on the truncated-Newton model-decrease test (pcg_solve.hpp) with this eta; 0.1 is
  // Ceres's default eta for ITERATIVE_SCHUR. With both defaults the CG iteration counts match Ceres's
  // ITERATIVE_SCHUR + SCHUR_JACOBI step for step (811 and 207 CG iterations in 10 LM steps on the banded
  // and collection 500-camera problems of the benchmark): the model test ends almost every solve.
  double model_tolerance = 0.1;
};
constexpr int kPcgMaxIterations = 10000;  // the kernel instantiation's MaxIterations

// C: parameters per camera (the camera model's; sba::kCnp = 9 for BAL cameras): tiles are C x C.
template <class T, int C = sba::kCnp>
class ReducedSolver {
 public:
  // pool: threads for the PCG product (ParallelTileProduct: the same bits for any thread count); null runs
  // the kernel's tile_product on the caller's thread.
  // free: solve over these free parameters (matrix-free with kMatrixFree, else the sparse path; null: the
  // per-image vectors).
  ReducedSolver(SolverKind kind, const Visibility& vis, const PcgSettings& pcg = PcgSettings(),
                WorkerPool* pool = nullptr, const FreeParameters* free = nullptr);
  ~ReducedSolver();
  // tiles: num_pairs * C^2 values (pair order of `vis`). Returns false if S is not positive definite.
  // delta_a: C per camera (0 for held parameters).
  bool solve(const T* tiles, const T* e, T* delta_a);
  // The matrix-free solve (kMatrixFree) from U* (C^2 per camera), the Jacobian blocks A (2C) and B (6 per
  // observation, CCS order), the same blocks in point order (abp, 2C + 6 words per observation:
  // ParallelSteps::point_order) and V*^-1 (9 per point). False if a Schur-Jacobi block or S is not positive definite. max_iterations > 0 caps
  // the CG iterations below the settings' limit (auto's budget, auto_solver.hpp).
  bool solve_matrix_free(const T* ustar, const T* A, const T* B, const T* vinv, const T* e, T* delta_a,
                         const T* abp, int max_iterations = 0);
  // CG iterations of the last solve (0 for the direct solvers).
  int last_iterations() const;
  // Whether the last CG solve met its tolerance or model test (false when it stopped at its iteration limit).
  bool last_converged() const;
  // With free parameters: d_theta of the last solve (empty otherwise).
  const std::vector<double>& free_step() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lmhls::ba
