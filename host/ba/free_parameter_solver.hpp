// The reduced camera solve over the free parameters (free_parameters.hpp) instead of the per-image vectors.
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
// in twice, S_jk + S_jk^T, as P^T S P requires. Only the lower triangle is kept and factored by CHOLMOD's
// supernodal LLT (as --solver sparse), the pattern analysed once.
#pragma once

#include <memory>
#include <vector>

#include "host/ba/free_parameters.hpp"
#include "host/ba/visibility.hpp"

namespace lmhls::ba {

template <class T>
class FreeParameterSolver {
 public:
  FreeParameterSolver(const Visibility& vis, const FreeParameters& free);
  ~FreeParameterSolver();
  // tiles: num_pairs * 81 values (pair order of `vis`), e: 9 per camera. Writes delta_a (9 per camera,
  // 0 for held parameters) and keeps d_theta. False if the system is not positive definite.
  bool solve(const T* tiles, const T* e, T* delta_a);
  const std::vector<double>& delta_theta() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lmhls::ba
