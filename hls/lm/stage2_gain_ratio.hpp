// Stage 2 (seed Table 2): gain ratio rho = (||f||^2 - ||f_new||^2) / (h^T (mu h - g)).
//
// Sign convention: g = J^T f (gradient of 1/2 ||f||^2) and stage 7 solves (A + mu I) h = -g. The linear
// model L(h) = 1/2 ||f + J h||^2 then predicts a decrease
//   L(0) - L(h) = -h^T g - 1/2 h^T A h = 1/2 h^T (mu h - g)        (using A h = -g - mu h),
// which is > 0 whenever h != 0. The actual decrease of 1/2 ||f||^2 over the predicted one is therefore
// rho = (cost - cost_new) / (h^T (mu h - g)), the seed's formula; with a robust loss, cost = sum rho(f_i^2)
// and g, A are the reweighted ones. A non-finite cost_new or a non-positive predicted decrease (rounding
// at convergence) yields rho = -1: the step is rejected.
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

// The decrease of the cost the linear model predicts for step h: h^T (mu h - g).
template <class T, int P>
inline T predicted_decrease(const T h[P], const T g[P], const T& mu) {
  T predicted = T(0);
GainPredicted:
  for (int k = 0; k < P; ++k) {
#pragma HLS UNROLL
    predicted = predicted + h[k] * (mu * h[k] - g[k]);
  }
  return predicted;
}

template <class T, int P>
inline T stage2_gain_ratio(const T& cost, const T& cost_new, const T h[P], const T g[P], const T& mu) {
  const T predicted = predicted_decrease<T, P>(h, g, mu);
  if (!hls_isfinite(cost_new) || !(predicted > T(0))) return T(-1);
  return (cost - cost_new) / predicted;
}

}  // namespace lmhls
