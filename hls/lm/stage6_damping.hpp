// Stage 6 (seed Table 2; Nielsen's update, Madsen, Nielsen & Tingleff 2004, §3.2, the seed's ref. [8]):
//   first iteration:  mu = tau * max diag(A)
//   rho > 0:          mu = mu * max(1/3, 1 - (2 rho - 1)^3),  nu = 2
//   otherwise:        mu = mu * nu,  nu = 2 nu
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

template <class T, int P>
inline void stage6_damping(bool first, bool accepted, const T& rho, const T& tau, const T A[P][P], T& mu, T& nu) {
  if (first) {
    T largest = A[0][0];
  DampingDiagonal:
    for (int k = 1; k < P; ++k) {
#pragma HLS UNROLL
      largest = hls_max(largest, A[k][k]);
    }
    mu = tau * largest;
    nu = T(2);
  } else if (accepted) {
    const T t = T(2) * rho - T(1);
    mu = mu * hls_max(T(1) / T(3), T(T(1) - t * t * t));
    nu = T(2);
  } else {
    mu = mu * nu;
    nu = nu * T(2);
  }
}

}  // namespace lmhls
