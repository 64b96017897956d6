// The Levenberg–Marquardt core: the seed's eight-stage flow (Lee & Jeong 2014, Fig. 2, Table 2), one
// function per stage, shared by every objective and architecture.
//
//   iteration 0:  1 f = F(x)             4 J   5 A, g   6 mu = tau max diag A   7 solve   8 stop?
//   iteration k:  1 f_new = F(x (+) h)   2 rho
//                 rho > 0 (case 1):  3 accept   4 J   5 A, g   6 mu update   7 solve   8 stop?
//                 rho <= 0 (case 2):                       6 mu update   7 solve   8 stop?
//
// "x + h" is the objective's retraction (a plain sum for vector parameters, a multiplicative rotation
// update for the orthonormal representation). Iteration 0 counts as case 1 (it computes J); the seed's
// Table 8 counts case 1 + case 2 = total the same way.
//
// An objective supplies (static polymorphism only; no virtual calls):
//   Scalar, State, kParams, kMaxResiduals, kFusedNormalEquations, Lanes (accumulator lanes)
//   int  residual_count() const;                    bool state_is_finite(const State&) const;
//   void residuals(const State&, Scalar f[]);       Scalar state_norm(const State&) const;
//   void retract(const State&, const Scalar h[], State&) const;
//   kFusedNormalEquations == false (stage 4 by forward differences, stage 5 by inner products):
//     Scalar parameter(const State&, int k) const;  void perturb(const State&, int k, Scalar d, State&) const;
//   kPrecisionStop == false: stage 8 is the seed's step test;
//   kPrecisionStop == true (stage 8 is the precision-aware test of stage8_stop.hpp):
//     Scalar cost_resolution(const Scalar& cost) const;   // delta_C, the rounding level of the cost
//   kFusedNormalEquations == true (one pass computes f, A and g at the trial point; A and g are kept only
//   if the step is accepted, so stages 1, 4 and 5 share the pass):
//     Scalar residuals_and_normal_equations(const State&, Scalar f[], RobustLoss, Scalar c, Scalar A[][P], Scalar g[]);
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/lm/lm_types.hpp"
#include "hls/lm/stage1_evaluate.hpp"
#include "hls/lm/stage2_gain_ratio.hpp"
#include "hls/lm/stage3_accept.hpp"
#include "hls/lm/stage4_jacobian.hpp"
#include "hls/lm/stage5_normal_equations.hpp"
#include "hls/lm/stage6_damping.hpp"
#include "hls/lm/stage7_solve.hpp"
#include "hls/lm/stage8_stop.hpp"

namespace lmhls {

template <class T, int P>
inline void copy_normal_equations(const T A_src[P][P], const T g_src[P], T A[P][P], T g[P]) {
CopyNormalRows:
  for (int r = 0; r < P; ++r) {
    g[r] = g_src[r];
  CopyNormalColumns:
    for (int c = 0; c < P; ++c) {
#pragma HLS UNROLL
      A[r][c] = A_src[r][c];
    }
  }
}

// Stages 4 and 5 for an objective without a fused pass.
template <class Obj, class T = typename Obj::Scalar>
inline void jacobian_and_normal_equations(Obj& obj, const typename Obj::State& x, const T f[Obj::kMaxResiduals],
                                          const LmSettings<T>& settings, T A[Obj::kParams][Obj::kParams],
                                          T g[Obj::kParams]) {
  constexpr int P = Obj::kParams;
  constexpr int M = Obj::kMaxResiduals;
  T J[P][M];
  T fw[M];
  const T eps_fd = settings.fd_relative_step > T(0) ? settings.fd_relative_step : default_fd_step<T>();
  stage4_jacobian(obj, x, f, J, eps_fd);
  apply_robust_weights<T, P, M>(J, f, fw, obj.residual_count(), settings.loss, settings.loss_scale);
  stage5_normal_equations<T, P, M, Obj::Lanes>(J, fw, obj.residual_count(), A, g);
}

// The two objective kinds differ in stages 1, 3 and 4-5. C++14 (what Vitis HLS documents) has no
// `if constexpr`, so the kind is chosen at compile time by specialising this policy on
// Obj::kFusedNormalEquations; both specialisations inline to the same straight-line code.
template <bool Fused>
struct ObjectivePath;

// Unfused: stage 1 evaluates f only; stage 3 keeps f_new; stages 4-5 build J and its normal equations.
template <>
struct ObjectivePath<false> {
  template <class Obj, class T>
  static T evaluate_trial(Obj& obj, const typename Obj::State& x, T f[Obj::kMaxResiduals],
                          const LmSettings<T>& settings, T[Obj::kParams][Obj::kParams], T[Obj::kParams]) {
    return stage1_evaluate(obj, x, f, settings.loss, settings.loss_scale);
  }
  template <class Obj, class T>
  static void accept(const Obj& obj, typename Obj::State& x, T f[Obj::kMaxResiduals], T& cost,
                     const typename Obj::State& x_new, const T f_new[Obj::kMaxResiduals], const T& cost_new) {
    stage3_accept(obj, x, f, cost, x_new, f_new, cost_new);
  }
  template <class Obj, class T>
  static void normal_equations(Obj& obj, const typename Obj::State& x, const T f[Obj::kMaxResiduals],
                               const LmSettings<T>& settings, const T[Obj::kParams][Obj::kParams],
                               const T[Obj::kParams], T A[Obj::kParams][Obj::kParams], T g[Obj::kParams]) {
    jacobian_and_normal_equations(obj, x, f, settings, A, g);
  }
};

// Fused: one pass computes f, A and g at the trial point into A_trial, g_trial; accepting copies them, and
// f is not needed again.
template <>
struct ObjectivePath<true> {
  template <class Obj, class T>
  static T evaluate_trial(Obj& obj, const typename Obj::State& x, T f[Obj::kMaxResiduals],
                          const LmSettings<T>& settings, T A_trial[Obj::kParams][Obj::kParams],
                          T g_trial[Obj::kParams]) {
    return obj.residuals_and_normal_equations(x, f, settings.loss, settings.loss_scale, A_trial, g_trial);
  }
  template <class Obj, class T>
  static void accept(const Obj&, typename Obj::State& x, T[Obj::kMaxResiduals], T& cost,
                     const typename Obj::State& x_new, const T[Obj::kMaxResiduals], const T& cost_new) {
    x = x_new;
    cost = cost_new;
  }
  template <class Obj, class T>
  static void normal_equations(Obj&, const typename Obj::State&, const T[Obj::kMaxResiduals],
                               const LmSettings<T>&, const T A_trial[Obj::kParams][Obj::kParams],
                               const T g_trial[Obj::kParams], T A[Obj::kParams][Obj::kParams],
                               T g[Obj::kParams]) {
    copy_normal_equations<T, Obj::kParams>(A_trial, g_trial, A, g);
  }
};

// Stage 8 of either kind, chosen at compile time like ObjectivePath.
template <bool PrecisionAware>
struct StopTest;

template <>
struct StopTest<false> {
  template <class Obj, class T>
  static StopReason test(const Obj& obj, const typename Obj::State& x, const T h[Obj::kParams],
                         const T[Obj::kParams], const T&, const LmSettings<T>& settings, bool, bool, const T&,
                         const T&, bool&) {
    return stage8_small_step<T, Obj::kParams>(h, obj.state_norm(x), settings.epsilon) ? StopReason::kStep
                                                                                     : StopReason::kNone;
  }
};

template <>
struct StopTest<true> {
  template <class Obj, class T>
  static StopReason test(const Obj& obj, const typename Obj::State& x, const T h[Obj::kParams],
                         const T g[Obj::kParams], const T& mu, const LmSettings<T>& settings, bool have_change,
                         bool change_trusted, const T& cost_change, const T& cost, bool& next_undamped) {
    return stage8_precision_stop<T, Obj::kParams>(h, g, mu, obj.state_norm(x), settings.epsilon, have_change,
                                                  change_trusted, cost_change, obj.cost_resolution(cost),
                                                  next_undamped);
  }
};

// Minimises sum rho(f_i(x)^2) from x (updated in place). Allocates nothing; all storage is on the stack,
// sized by the objective's compile-time maxima.
template <class Obj, class T = typename Obj::Scalar>
inline LmResult<T> lm_solve(Obj& obj, typename Obj::State& x, const LmSettings<T>& settings) {
  constexpr int P = Obj::kParams;
  constexpr int M = Obj::kMaxResiduals;
  LmResult<T> result;
  if (!obj.state_is_finite(x) || settings.max_iterations < 1) {
    result.status = LmStatus::kNonFiniteInput;
    return result;
  }

  T f[M];
  T f_new[M];
  T A[P][P];
  T g[P];
  T A_trial[P][P];
  T g_trial[P];
  T h[P] = {};
  typename Obj::State x_new;
  T mu = T(0);
  T nu = T(2);
  T rho = T(0);

  using Path = ObjectivePath<Obj::kFusedNormalEquations>;
  using Stop = StopTest<Obj::kPrecisionStop>;
  T cost_change = T(0);    // |C - C_new| of the step evaluated in this iteration
  bool step_undamped = false;  // the step h about to be evaluated is undamped (stage8_stop.hpp)
  T cost = Path::evaluate_trial(obj, x, f, settings, A_trial, g_trial);  // stage 1, iteration 0
  result.cost_initial = cost;
  if (!hls_isfinite(cost)) {
    result.status = LmStatus::kNonFiniteInput;
    result.cost_final = cost;
    return result;
  }

  result.status = LmStatus::kMaxIterations;
LmIterations:
  for (int iter = 0; iter < settings.max_iterations; ++iter) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=200
    bool accepted = true;
    if (iter > 0) {
      obj.retract(x, h, x_new);                                                // stage 1
      const T cost_new = Path::evaluate_trial(obj, x_new, f_new, settings, A_trial, g_trial);
      rho = stage2_gain_ratio<T, P>(cost, cost_new, h, g, mu);                // stage 2
      cost_change = hls_abs(T(cost - cost_new));
      accepted = rho > T(0);
      if (accepted) Path::accept(obj, x, f, cost, x_new, f_new, cost_new);     // stage 3
    }
    if (accepted) {
      ++result.counters.case1;
      Path::normal_equations(obj, x, f, settings, A_trial, g_trial, A, g);    // stages 4-5 (fused: copy)
    } else {
      ++result.counters.case2;
    }
    ++result.counters.iterations;
    stage6_damping<T, P>(iter == 0, accepted, rho, settings.tau, A, mu, nu);  // stage 6
    if (!stage7_solve<T, P>(settings.solver, A, g, mu, h)) {                // stage 7
      result.status = LmStatus::kSingular;
      break;
    }
    const bool change_trusted = !accepted || step_undamped;
    const StopReason stop =
        Stop::test(obj, x, h, g, mu, settings, iter > 0, change_trusted, cost_change, cost, step_undamped);  // 8
    if (stop != StopReason::kNone) {
      result.status = LmStatus::kConverged;
      result.stop_reason = stop;
      break;
    }
  }
  result.cost_final = cost;
  result.mu_final = mu;
  return result;
}

}  // namespace lmhls
