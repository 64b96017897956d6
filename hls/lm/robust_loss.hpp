// rho(s) and rho'(s) of the robust losses in lm_types.hpp, s = f^2 >= 0.
#pragma once

#include <cmath>

#include "hls/common/hls_math.hpp"
#include "hls/lm/lm_types.hpp"

namespace lmhls {

template <class T>
inline T robust_rho(RobustLoss loss, const T& s, const T& c) {
  if (loss == RobustLoss::kHuber) {
    const T c2 = c * c;
    return s <= c2 ? s : T(T(2) * c * hls_sqrt(s) - c2);
  }
  if (loss == RobustLoss::kCauchy) {
    using std::log;
    const T c2 = c * c;
    return c2 * log(T(1) + s / c2);
  }
  return s;
}

template <class T>
inline T robust_weight(RobustLoss loss, const T& s, const T& c) {
  if (loss == RobustLoss::kHuber) return s <= c * c ? T(1) : T(c / hls_sqrt(s));
  if (loss == RobustLoss::kCauchy) return T(1) / (T(1) + s / (c * c));
  return T(1);
}

}  // namespace lmhls
