// BAL camera model: angle-axis rotation, translation, focal length and two radial distortion terms.
//
// Rodrigues (theta = |w|):  R = I + a [w]x + b [w]x^2,  a = sin(theta)/theta,  b = (1 - cos(theta))/theta^2.
// The left Jacobian of SO(3), used by the analytic rotation derivative (jacobian.hpp), is
//   J_l = I + b [w]x + c [w]x^2,  c = (theta - sin(theta))/theta^3.
// a, b, c lose relative accuracy ~eps/theta^2 when evaluated directly (cancellation), so for
// theta^2 < 1e-4 their Taylor series to theta^4 are used instead; the first dropped term is theta^6/5040
// <= 2e-16, below double rounding, and the direct formulas at theta^2 = 1e-4 err by eps/1e-4 relative on a
// term that is itself O(theta^2), i.e. at the eps level in R. The same threshold serves float.
//
// Projection (BAL): P = R X + t,  p = -P / P_z,  rho = |p|^2,  r = 1 + k1 rho + k2 rho^2,  x = f r p.
#pragma once

#include <cmath>

#include "hls/common/hls_math.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// a, b, c of the header comment for rotation vector w.
template <class T>
inline void rotation_coefficients(const T w[3], T& a, T& b, T& c) {
  const T t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  if (t2 < T(1e-4)) {
    const T t4 = t2 * t2;
    a = T(1) - t2 / T(6) + t4 / T(120);
    b = T(0.5) - t2 / T(24) + t4 / T(720);
    c = T(1) / T(6) - t2 / T(120) + t4 / T(5040);
  } else {
    const T theta = hls_sqrt(t2);
    const T s = hls_sin(theta);
    const T co = hls_cos(theta);
    a = s / theta;
    b = (T(1) - co) / t2;
    c = (theta - s) / (t2 * theta);
  }
}

// R = cos(theta) I + a [w]x + b w w^T  (since [w]x^2 = w w^T - theta^2 I and 1 - b theta^2 = cos theta).
template <class T>
inline void rotation_matrix(const T w[3], T a, T b, T R[9]) {
  const T t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const T co = T(1) - b * t2;
RotationRows:
  for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
  RotationCols:
    for (int c = 0; c < 3; ++c) {
#pragma HLS UNROLL
      R[3 * r + c] = b * w[r] * w[c] + (r == c ? co : T(0));
    }
  }
  R[1] -= a * w[2];
  R[2] += a * w[1];
  R[3] += a * w[2];
  R[5] -= a * w[0];
  R[6] -= a * w[1];
  R[7] += a * w[0];
}

// Intermediate values of one projection, kept because the Jacobian reuses them.
template <class T>
struct Projection {
  T R[9];    // rotation matrix
  T q[3];    // R X
  T P[3];    // R X + t
  T p[2];    // -P / P_z
  T rho;     // |p|^2
  T r;       // 1 + k1 rho + k2 rho^2
  T x[2];    // f r p
};

// Projects point X with camera cam (9 parameters) whose rotation matrix pr.R is already set (once per
// camera: a camera's observations share it).
template <class T>
inline void project_rotated(const T cam[kCnp], const T X[kPnp], Projection<T>& pr) {
ProjectRotate:
  for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
    pr.q[r] = pr.R[3 * r] * X[0] + pr.R[3 * r + 1] * X[1] + pr.R[3 * r + 2] * X[2];
    pr.P[r] = pr.q[r] + cam[3 + r];
  }
  const T inv_z = T(-1) / pr.P[2];
  pr.p[0] = pr.P[0] * inv_z;
  pr.p[1] = pr.P[1] * inv_z;
  pr.rho = pr.p[0] * pr.p[0] + pr.p[1] * pr.p[1];
  pr.r = T(1) + pr.rho * (cam[7] + cam[8] * pr.rho);
  const T fr = cam[6] * pr.r;
  pr.x[0] = fr * pr.p[0];
  pr.x[1] = fr * pr.p[1];
}

// Projects point X with camera cam (9 parameters); R and the coefficients are recomputed from cam.
template <class T>
inline void project(const T cam[kCnp], const T X[kPnp], Projection<T>& pr, T& a, T& b, T& c) {
  rotation_coefficients(cam, a, b, c);
  rotation_matrix(cam, a, b, pr.R);
  project_rotated(cam, X, pr);
}

// Predicted image point only.
template <class T>
inline void project_point(const T cam[kCnp], const T X[kPnp], T x[kMnp]) {
  Projection<T> pr;
  T a, b, c;
  project(cam, X, pr, a, b, c);
  x[0] = pr.x[0];
  x[1] = pr.x[1];
}

}  // namespace sba
}  // namespace lmhls
