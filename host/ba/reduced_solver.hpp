// Solve of the reduced camera system S delta_a = e (Algorithm 1, line 12) from the S-tile engine's
// upper-triangle 9x9 tiles.
//   dense:  S scattered into a dense 9m x 9m matrix (upper triangle) and factored by Eigen's blocked
//           Cholesky (LLT, in place, no allocation after setup) -- the role MAGMA plays in the seed (§3.6).
//   sparse: S kept in a compressed-column matrix whose pattern (the pair list) is fixed, analysed once
//           (AMD ordering, symbolic factorisation) and refactored numerically every iteration with
//           Eigen's SimplicialLDLT, for problems whose S does not fit densely.
//   kernel: the dense Cholesky HLS kernel hls/sba/s_solve.hpp in C-simulation (the step the cycle model
//           counts), up to 1024 cameras; slower in C-simulation than Eigen's blocked LLT.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/ba/visibility.hpp"

namespace lmhls::ba {

// kAuto: dense when at least half of the upper-triangle tiles of S are nonzero (and S has at most 1000
// cameras), sparse otherwise -- on the benchmark problems dense wins on the 84 %-full Ladybug S and sparse
// on banded sequences of 100+ cameras.
enum class SolverKind { kDense, kSparse, kAuto, kKernel };

SolverKind parse_solver(const std::string& name);  // "dense" | "sparse" | "auto" | "kernel", else UserError(kUsage)
// The concrete solver kAuto picks for this layout.
SolverKind resolve_solver(SolverKind kind, const Visibility& vis);
const char* solver_name(SolverKind kind);

template <class T>
class ReducedSolver {
 public:
  ReducedSolver(SolverKind kind, const Visibility& vis);
  ~ReducedSolver();
  // tiles: num_pairs * 81 values (pair order of `vis`). Returns false if S is not positive definite.
  bool solve(const T* tiles, const T* e, T* delta_a);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lmhls::ba
