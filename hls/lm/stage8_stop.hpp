// Stage 8 (seed Table 2): stop when ||h|| <= eps (||x|| + eps) (Madsen, Nielsen & Tingleff, eq. 3.2b).
// The iteration limit is checked by the loop itself (lm_core.hpp).
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

template <class T, int P>
inline bool stage8_small_step(const T h[P], const T& x_norm, const T& eps) {
  T h2 = T(0);
StepNorm:
  for (int k = 0; k < P; ++k) {
#pragma HLS UNROLL
    h2 = h2 + h[k] * h[k];
  }
  return hls_sqrt(h2) <= eps * (x_norm + eps);
}

}  // namespace lmhls
