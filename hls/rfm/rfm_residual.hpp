// Per-match residual of a fundamental matrix (seed §IV.3, eqs. 10-11), convention m2^T F m1 = 0 with
// m1 = (x1, y1, 1) in image 1 and m2 = (x2, y2, 1) in image 2.
//
//   l2 = F m1       epipolar line of m1 in image 2   (the seed's e')
//   l1 = F^T m2     epipolar line of m2 in image 1   (the seed's e)
//   r  = m2^T F m1 = m2 . l2
// Symmetric epipolar distance (seed eq. 11, with per-image pixel weights w1, w2, see rfm_types.hpp):
//   f = r * sqrt(w1 / (l1x^2 + l1y^2) + w2 / (l2x^2 + l2y^2))
// Sampson distance (Hartley & Zisserman, eq. 11.9), in the same weighted coordinates:
//   f = r / sqrt((l1x^2 + l1y^2) / w1 + (l2x^2 + l2y^2) / w2)
// The seed writes f = sqrt((...) r^2) >= 0. We keep the sign of r: f^2 and so the cost are the same, but f
// is smooth where r crosses 0, while |r| has a kink there on which a finite-difference Jacobian is wrong.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/rfm/rfm_types.hpp"

namespace lmhls {

template <class T>
struct EpipolarTerms {
  T r;
  T n1;  // l1x^2 + l1y^2
  T n2;  // l2x^2 + l2y^2
};

template <class T>
inline EpipolarTerms<T> epipolar_terms(const T F[3][3], const T& x1, const T& y1, const T& x2, const T& y2) {
  const T l2x = F[0][0] * x1 + F[0][1] * y1 + F[0][2];
  const T l2y = F[1][0] * x1 + F[1][1] * y1 + F[1][2];
  const T l2z = F[2][0] * x1 + F[2][1] * y1 + F[2][2];
  const T l1x = F[0][0] * x2 + F[1][0] * y2 + F[2][0];
  const T l1y = F[0][1] * x2 + F[1][1] * y2 + F[2][1];
  EpipolarTerms<T> t;
  t.r = x2 * l2x + y2 * l2y + l2z;
  t.n1 = l1x * l1x + l1y * l1y;
  t.n2 = l2x * l2x + l2y * l2y;
  return t;
}

template <class T>
inline T epipolar_residual(RfmResidual kind, const EpipolarTerms<T>& t, const T& w1, const T& w2) {
  if (kind == RfmResidual::kSampson) return t.r / hls_sqrt(t.n1 / w1 + t.n2 / w2);
  return t.r * hls_sqrt(w1 / t.n1 + w2 / t.n2);
}

}  // namespace lmhls
