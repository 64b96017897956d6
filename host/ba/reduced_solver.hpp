// Solve of the reduced camera system S delta_a = e (Algorithm 1, line 12) from the S-tile engine's
// upper-triangle 9x9 tiles.
//   dense:  S scattered into a dense 9m x 9m matrix (upper triangle) and factored by Eigen's blocked
//           Cholesky (LLT, in place, no allocation after setup) -- the role MAGMA plays in the seed (§3.6).
//   sparse: S kept in a compressed-column matrix whose pattern (the pair list) is fixed, analysed once
//           (CHOLMOD's fill-reducing ordering and supernodal symbolic factorisation) and refactored
//           numerically every iteration by CHOLMOD's supernodal LLT (what Ceres's SPARSE_SCHUR uses).
//           CHOLMOD factors in double: float runs convert S and e to double and the step back.
//   pcg:    preconditioned conjugate gradients on the tiles (hls/sba/pcg_solve.hpp in C-simulation,
//           Schur-Jacobi preconditioner, forcing tolerance on the relative residual): the inexact Newton
//           step of Agarwal et al. 2010 / Ceres's ITERATIVE_SCHUR, no factorisation and no fill-in.
//   kernel: the dense Cholesky HLS kernel hls/sba/s_solve.hpp in C-simulation (the step the cycle model
//           counts), up to 1024 cameras; slower in C-simulation than Eigen's blocked LLT.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {

// kAuto chooses by size and density of S (see auto_solver_reason for the rule and its measurements).
enum class SolverKind { kDense, kSparse, kAuto, kKernel, kPcg };

// "dense" | "sparse" | "auto" | "kernel" | "pcg", else UserError(kUsage)
SolverKind parse_solver(const std::string& name);
// The concrete solver kAuto picks for this layout.
SolverKind resolve_solver(SolverKind kind, const Visibility& vis);
// Why kAuto picks what it picks for this layout (one sentence, for the log and the JSON); for an explicit
// kind, "requested".
std::string solver_reason(SolverKind kind, const Visibility& vis);
const char* solver_name(SolverKind kind);

// PCG settings (kPcg only).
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

template <class T>
class ReducedSolver {
 public:
  // pool: threads for the PCG product (ParallelTileProduct: the same bits for any thread count); null runs
  // the kernel's tile_product on the caller's thread.
  ReducedSolver(SolverKind kind, const Visibility& vis, const PcgSettings& pcg = PcgSettings(),
                WorkerPool* pool = nullptr);
  ~ReducedSolver();
  // tiles: num_pairs * 81 values (pair order of `vis`). Returns false if S is not positive definite.
  bool solve(const T* tiles, const T* e, T* delta_a);
  // CG iterations of the last solve (0 for the direct solvers).
  int last_iterations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lmhls::ba
