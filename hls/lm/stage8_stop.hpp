// Stage 8 (seed Table 2): the stop test, in two forms. The iteration limit is checked by the loop itself
// (lm_core.hpp).
//
// 1. The seed's test (architecture `seed`, and any objective with kPrecisionStop == false):
//      stop when ||h|| <= eps (||x|| + eps)          (Madsen, Nielsen & Tingleff 2004, eq. 3.2b)
//    with a fixed eps (seed Table 1: 1e-8). Kept unchanged so the Table 8 reproduction stays as it is.
//
// 2. The precision-aware test (architecture `stream`, kPrecisionStop == true): stop when no further
//    decrease of the cost can be observed at the working precision.
//
//    Derivation. Let u be the unit roundoff of T (2^-24 float, 2^-53 double) and C the computed cost
//    sum_i f_i^2. The test asks whether a change of C is observable, i.e. larger than the rounding noise
//    of two evaluations of C at nearby points:
//    (a) Rounding of each residual. The stream residual is f = r sqrt(S) with r = q^T D p, p = V^T m1,
//        q = U^T m2 (rfm_objective_stream.hpp). r is the small difference of terms of size |m1| |m2| (U, V
//        orthogonal, |D| = 1), so its absolute error is about k_r u |m1| |m2| with k_r ~ 4 roundings along
//        p, q and r, whatever the size of r (near the minimum r is small and its relative error large).
//        sqrt(S) ~ sqrt(w1 + w2) / |m| for lines through points of size |m|, so
//          |delta f_i| <= k_r u |m| sqrt(w1 + w2) ~ 4 sqrt(3) u sqrt(w1 + w2) =: sigma_f
//        in Hartley-normalised coordinates (|m|^2 = 1 + x^2 + y^2 ~ 3).
//        These errors are rounding errors of different data, with no common sign, so their effect on
//        delta C = 2 sum_i f_i delta f_i adds in quadrature: sd(delta C) <= 2 sigma_f sqrt(C). (The
//        worst case, all signs aligned, is 2 sigma_f sqrt(n C); stopping on it would end runs while
//        real decrease 10-60 times the noise is left, so we use the statistical size, at 3 sd.)
//    (b) Rounding of the sum itself: n terms in Lanes partial sums and a tree; random-walk size
//        ~ sqrt(n) u C, and the relative error of each f_i^2 from the chain rule averages out the same way:
//        4 sqrt(n) u C bounds both.
//    So the cost's resolution is
//          delta_C = u (40 sqrt((w1 + w2) C) + 4 sqrt(n) C)        (40 >= 3 * 2 * 4 sqrt(3) = 41.6 ~ 40),
//    supplied by the objective (cost_resolution()). Measured on the synthetic sets of the tests, float's
//    |C_float - C_double| at the same point stays below 0.2 delta_C (testbench/rfm/lm_stage_test.cpp,
//    CostResolutionBoundsFloatRounding, checks it at 50 points per set).
//    Damping. A small predicted decrease means convergence only if the damping does not dominate the
//    step: for mu >> the curvature along h, h ~ -g / mu and h^T (mu h - g) ~ |g|^2 / mu is small however
//    far the minimum is (with the seed's tau = 1e-3 the first steps are damped like this). Along the step's
//    direction, with curvature lambda_h = h^T A h / |h|^2, the undamped (Gauss-Newton) gain exceeds the
//    damped prediction by the factor 1 + mu^2 / (lambda_h (lambda_h + 2 mu)), which is <= 4/3 when
//    mu <= lambda_h. So the tests that read "no decrease is possible" from a damped step require
//        mu |h|^2 <= h^T A h,   i.e. (with A h = -g - mu h)   3 mu |h|^2 <= h^T (mu h - g),
//    which costs no extra operator (|h|^2 and h^T (mu h - g) are computed anyway), and allow for the 4/3.
//    Stop when any of these holds:
//    - cost change: the step just evaluated changed the cost by |C - C_new| <= delta_C and was either
//      rejected, or accepted from an undamped step: the cost has stopped moving, and an accept/reject
//      decision on it would be a coin toss (this is what made float runs end in 5-8 rejected steps). A
//      rejected step is trusted even when damped: rejection only raises mu, so the steps that follow are
//      shorter still;
//    - predicted decrease (the gradient test): the next step is undamped in the sense above and
//      (4/3) h^T (mu h - g) <= delta_C. With (A + mu I) h = -g the prediction is
//      g^T (A + mu I)^-1 (A + 2 mu I) (A + mu I)^-1 g, the gradient measured in the model's metric, so
//      this says no step the model proposes can be observed;
//    - step: ||h|| <= eps_x (||x|| + eps_x), eps_x = max(eps, 4 u): x (+) h rounds to x when the step
//      is a few units in the last place of the state (entries of U, V and s are O(1)); the user's eps
//      can only make the test stop earlier, never later than the precision allows.
//    float and double then each stop at their own resolution rather than at one fixed eps.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/lm/lm_types.hpp"
#include "hls/lm/stage2_gain_ratio.hpp"

namespace lmhls {

template <class T, int P>
inline T step_norm(const T h[P]) {
  T h2 = T(0);
StepNorm:
  for (int k = 0; k < P; ++k) {
#pragma HLS UNROLL
    h2 = h2 + h[k] * h[k];
  }
  return hls_sqrt(h2);
}

// The seed's test.
template <class T, int P>
inline bool stage8_small_step(const T h[P], const T& x_norm, const T& eps) {
  return step_norm<T, P>(h) <= eps * (x_norm + eps);
}

// Unit roundoff of the working precision: half the machine epsilon.
template <class T>
inline T unit_roundoff() {
  return T(0.5 * NumericTraits<T>::kEps);
}

// The precision-aware test. cost_change = |C - C_new| of the step just evaluated (have_change false on
// iteration 0), change_trusted = that step was rejected or undamped, resolution = delta_C above.
// next_undamped receives whether the step h is undamped (3 mu |h|^2 <= h^T (mu h - g)), for the next
// iteration's change_trusted.
template <class T, int P>
inline StopReason stage8_precision_stop(const T h[P], const T g[P], const T& mu, const T& x_norm, const T& eps,
                                        bool have_change, bool change_trusted, const T& cost_change,
                                        const T& resolution, bool& next_undamped) {
  T h2 = T(0);
StopStepNorm:
  for (int k = 0; k < P; ++k) {
#pragma HLS UNROLL
    h2 = h2 + h[k] * h[k];
  }
  const T predicted = predicted_decrease<T, P>(h, g, mu);
  next_undamped = T(3) * mu * h2 <= predicted;
  const T eps_x = hls_max(eps, T(T(4) * unit_roundoff<T>()));
  if (have_change && change_trusted && cost_change <= resolution) return StopReason::kCostChange;
  if (next_undamped && T(4) * predicted <= T(3) * resolution) return StopReason::kPredictedDecrease;
  if (hls_sqrt(h2) <= eps_x * (x_norm + eps_x)) return StopReason::kStep;
  return StopReason::kNone;
}

}  // namespace lmhls
