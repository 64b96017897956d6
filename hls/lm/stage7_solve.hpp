// Stage 7 (seed Table 2): solve (A + mu I) h = -g with the selected fixed-size solver.
#pragma once

#include "hls/linalg/ldlt_solve.hpp"
#include "hls/linalg/row_reduction_solve.hpp"
#include "hls/lm/lm_types.hpp"

namespace lmhls {

// Returns false when the damped system is singular to working precision.
template <class T, int P>
inline bool stage7_solve(LmSolver solver, const T A[P][P], const T g[P], const T& mu, T h[P]) {
  T M[P][P];
  T rhs[P];
DampedSystem:
  for (int r = 0; r < P; ++r) {
    rhs[r] = -g[r];
  DampedSystemColumns:
    for (int c = 0; c < P; ++c) {
#pragma HLS UNROLL
      M[r][c] = r == c ? T(A[r][c] + mu) : A[r][c];
    }
  }
  return solver == LmSolver::kRowReduction ? row_reduction_solve<T, P>(M, rhs, h) : ldlt_solve<T, P>(M, rhs, h);
}

}  // namespace lmhls
