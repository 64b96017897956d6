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
//    sum_i f_i^2. What the core can see of the cost is limited by the rounding of C itself:
//    (a) Rounding of each residual. The stream residual is f = r sqrt(S) with r = q^T D p, p = V^T m1,
//        q = U^T m2 (rfm_objective_stream.hpp). r is the small difference of terms of size |m1| |m2| (U, V
//        orthogonal, |D| = 1), so its absolute error is about k_r u |m1| |m2| with k_r the few roundings
//        along p, q and r (~4), whatever the size of r: near the minimum the relative error of r is large.
//        sqrt(S) ~ sqrt(w1 + w2) / |m| for lines through points of size |m|, so
//          |delta f_i| <= k_r u |m| sqrt(w1 + w2),   and in Hartley-normalised coordinates |m| ~ sqrt(3).
//        The cost moves by 2 sum |f_i| |delta f_i| <= 2 k_r sqrt(3) u sqrt(w1 + w2) sqrt(n C)
//        (Cauchy-Schwarz: sum |f_i| <= sqrt(n C)). We take kappa_r = 16 >= 2 * 4 * sqrt(3) = 13.9.
//    (b) Rounding of the sum itself: n terms through L lanes and a log2 L tree, and the relative error
//        of each f_i^2 from the chain rule (about 30 operations): at most (32 + n) u C.
//    So the cost's resolution is
//          delta_C = u (kappa_r sqrt((w1 + w2) n C) + (32 + n) C),
//    supplied by the objective (cost_resolution()). Measured on the synthetic sets of the tests, float's
//    |C_float - C_double| at the same point is at most 1.2 u sqrt((w1 + w2) n C), so the bound holds with
//    a margin of ~13 (testbench/rfm/stage_table_test.cpp pins it).
//    Stop when any of these holds:
//    - cost change: the step just evaluated changed the cost by |C - C_new| <= delta_C, accepted or not:
//      the cost has stopped moving, and an accept/reject decision on it would be a coin toss (this is
//      what made float runs end in 5-8 rejected steps);
//    - gradient: the decrease the linear model predicts for the next step, h^T (mu h - g) (stage 2),
//      is <= delta_C. With (A + mu I) h = -g this is g^T (A + mu I)^-1 (A + 2 mu I) (A + mu I)^-1 g, the
//      gradient measured in the model's metric: no step the model proposes can be observed;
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
// iteration 0), resolution = delta_C above.
template <class T, int P>
inline StopReason stage8_precision_stop(const T h[P], const T g[P], const T& mu, const T& x_norm, const T& eps,
                                        bool have_change, const T& cost_change, const T& resolution) {
  if (have_change && cost_change <= resolution) return StopReason::kCostChange;
  if (predicted_decrease<T, P>(h, g, mu) <= resolution) return StopReason::kPredictedDecrease;
  const T eps_x = hls_max(eps, T(T(4) * unit_roundoff<T>()));
  if (stage8_small_step<T, P>(h, x_norm, eps_x)) return StopReason::kStep;
  return StopReason::kNone;
}

}  // namespace lmhls
