// Robust losses rho(s) of a squared residual s = |f|^2 >= 0, shared by the RFM LM core (hls/lm, hls/rfm)
// and the SBA kernels (hls/sba): the cost becomes sum rho(s_i) (bundle adjustment: 1/2 sum rho(s_o)) instead
// of sum s_i, so gross outliers (mismatched features) stop dominating the fit. As Ceres's BAL example
// (bundle_adjuster.cc, --robustify: HuberLoss) and Ceres's loss functions define them, with scale c:
//   none:   rho(s) = s
//   Huber:  rho(s) = s                 for s <= c^2,   2 c sqrt(s) - c^2  otherwise
//   Cauchy: rho(s) = c^2 log(1 + s / c^2)
//
// Gauss-Newton on the robust cost (Triggs et al., "Bundle Adjustment -- a Modern Synthesis", §4.3; Ceres's
// Corrector) replaces f_i by sqrt(rho'_i) (1 - alpha_i)^-1 f_i and J_i by sqrt(rho'_i) (I - alpha_i
// f_i f_i^T / s_i) J_i, alpha_i = 1 - sqrt(1 + 2 s_i rho''_i / rho'_i), applied only where rho''_i > 0
// (Ceres clamps alpha to 0 where rho'' <= 0, where the full correction could make the model indefinite).
// Both losses here have rho'' <= 0 everywhere (Huber: 0 inside, -c / (2 s^1.5) outside; Cauchy:
// -rho'^2 / c^2), so the correction is exactly iteratively reweighted least squares: f_i and row i of J
// are scaled by sqrt(rho'_i), with
//   Huber rho' = min(1, c / sqrt(s)),   Cauchy rho' = 1 / (1 + s / c^2),   none rho' = 1.
#pragma once

#include <cmath>

#include "hls/common/hls_math.hpp"

namespace lmhls {

enum class RobustLoss : int {
  kNone = 0,    // rho(s) = s: plain least squares
  kHuber = 1,   // rho(s) = s for s <= c^2, 2 c sqrt(s) - c^2 beyond
  kCauchy = 2,  // rho(s) = c^2 log(1 + s / c^2)
};

// How rho evaluates the Cauchy logarithm log(1 + u), u = s / c^2. The two are the same function and differ
// only in rounding, so each kernel keeps the form its results are pinned to:
//   kLogOfSum: log(1 + u), an adder and a logarithm (the RFM kernels; hls/fpu/timed_scalar.hpp times it);
//   kLog1p:    log1p(u), accurate for small u too (the SBA kernels, evaluated in float or double only).
enum class CauchyLog : int { kLogOfSum = 0, kLog1p = 1 };

template <CauchyLog Form>
struct CauchyLogarithm;

template <>
struct CauchyLogarithm<CauchyLog::kLogOfSum> {
  template <class T>
  static T of(const T& u) {
    using std::log;
    return log(T(1) + u);
  }
};

template <>
struct CauchyLogarithm<CauchyLog::kLog1p> {
  template <class T>
  static T of(const T& u) {
    using std::log1p;
    return log1p(u);
  }
};

// rho(s) at scale c.
template <CauchyLog Form = CauchyLog::kLogOfSum, class T>
inline T robust_rho(RobustLoss loss, const T& s, const T& c) {
  if (loss == RobustLoss::kHuber) {
    const T c2 = c * c;
    return s <= c2 ? s : T(T(2) * c * hls_sqrt(s) - c2);
  }
  if (loss == RobustLoss::kCauchy) {
    const T c2 = c * c;
    return c2 * CauchyLogarithm<Form>::of(T(s / c2));
  }
  return s;
}

// rho'(s) at scale c: the IRLS weight of a residual with squared norm s.
template <class T>
inline T robust_weight(RobustLoss loss, const T& s, const T& c) {
  if (loss == RobustLoss::kHuber) return s <= c * c ? T(1) : T(c / hls_sqrt(s));
  if (loss == RobustLoss::kCauchy) return T(1) / (T(1) + s / (c * c));
  return T(1);
}

}  // namespace lmhls
