// Types shared by the stages of the Levenberg–Marquardt core (hls/lm/lm_core.hpp).
#pragma once

#include "hls/common/robust_loss.hpp"

namespace lmhls {

enum class LmStatus : int {
  kConverged = 0,       // stage 8: the stop test held (StopReason says which part)
  kMaxIterations = 1,   // stage 8: the iteration limit was reached first
  kSingular = 2,        // stage 7: (A + mu I) could not be factorised
  kNonFiniteInput = 3,  // x0 or the data are not finite, or f(x0) is not
  kInvalidSize = 4,     // runtime size outside [minimum, template maximum]
};

enum class LmSolver : int {
  kLdlt = 0,          // Cholesky LDL^T of the SPD system (default)
  kRowReduction = 1,  // the seed's Gaussian row reduction (its ref. [7]) with partial pivoting
};

template <class T>
struct LmSettings {
  T tau = T(1e-3);          // mu_0 = tau * max diag(A) (seed Table 1)
  T epsilon = T(1e-8);      // stage 8 threshold (seed Table 1)
  int max_iterations = 200;  // seed Table 1
  LmSolver solver = LmSolver::kLdlt;
  RobustLoss loss = RobustLoss::kNone;  // hls/common/robust_loss.hpp: the cost is sum rho(f_i^2)
  T loss_scale = T(1);  // c above, in the units of the residuals
  T fd_relative_step = T(0);  // forward-difference step factor; 0 = default for T (see stage 4)
};

// Which part of stage 8 ended a converged run (hls/lm/stage8_stop.hpp); the seed's test is kStep.
enum class StopReason : int {
  kNone = 0,               // not converged
  kCostChange = 1,         // |C - C_new| of the last step within the cost's rounding
  kPredictedDecrease = 2,  // the next step's predicted decrease within the cost's rounding
  kStep = 3,               // ||h|| <= eps (||x|| + eps)
};

struct LmCounters {
  int iterations = 0;  // passes through stages 1..8
  int case1 = 0;       // passes that (re)computed J, A and g: the first and every accepted step (seed Table 6)
  int case2 = 0;       // rejected steps: damping and solve only
};

template <class T>
struct LmResult {
  LmStatus status = LmStatus::kNonFiniteInput;
  LmCounters counters;
  T cost_initial = T(0);  // sum rho(f_i^2) at x0
  T cost_final = T(0);    // at the returned x
  T mu_final = T(0);
  StopReason stop_reason = StopReason::kNone;
};

}  // namespace lmhls
