// COLMAP's OPENCV and OPENCV_FISHEYE camera models (colmap/sensor/models.h: OpenCVCameraModel,
// OpenCVFisheyeCameraModel) as the kernels see them: the interface of BalCamera (jacobian.hpp), 14
// parameters per camera,
//   OpencvCamera:         [w0 w1 w2, t0 t1 t2, fx, fy, cx, cy, k1, k2, p1, p2]
//   OpencvFisheyeCamera:  [w0 w1 w2, t0 t1 t2, fx, fy, cx, cy, k1, k2, k3, k4]
// w the angle-axis rotation exactly as BAL's (camera_model.hpp), and COLMAP's conventions, not BAL's:
// the camera looks along +z, image y points down, no sign flip:
//   Xc = R(w) X + t,   u = Xc_x / Xc_z,   v = Xc_y / Xc_z,
//   (xd, yd) = (u + du, v + dv)   (the distortion below),
//   x = fx xd + cx,   y = fy yd + cy.
//
// Distortion.
//   OPENCV:  rho = u^2 + v^2,  radial = k1 rho + k2 rho^2,
//            du = u radial + 2 p1 u v + p2 (rho + 2 u^2),   dv = v radial + 2 p2 u v + p1 (rho + 2 v^2).
//   OPENCV_FISHEYE:  r = sqrt(rho), theta = atan(r), thetad = theta (1 + k1 theta^2 + ... + k4 theta^8),
//            xd = u thetad / r,  yd = v thetad / r   (COLMAP: du = u thetad / r - u, dv likewise).
//   Both fisheye factors are functions of rho alone: with a(rho) = theta / r (even in r, analytic in rho)
//   and P(s) = 1 + k1 s + k2 s^2 + k3 s^3 + k4 s^4,
//            xd = u g,  yd = v g,   g(rho) = a P(theta^2),   theta^2 = a^2 rho,
//   so the model is evaluated without any division by r.
//
// Fisheye near the optical axis. COLMAP (models.h, FisheyeFromNormal today; OpenCVFisheyeCameraModel::
// Distortion in the older base/camera_models.h, same formula) applies the atan only if
// r > std::numeric_limits<double>::epsilon() (cast to T, so 2.2e-16 in float too) and otherwise leaves
// (u, v) undistorted (du = dv = 0). Here no such branch: a and its derivative a' = da/drho are taken from
// their series below rho0 = 1e-4,
//   a  = 1 - rho/3 + rho^2/5 - rho^3/7 + rho^4/9      (dropped: rho^5/11 <= 1e-21),
//   a' = -1/3 + 2 rho/5 - 3 rho^2/7 + 4 rho^3/9       (its derivative; dropped: 5 rho^4/11 <= 4.5e-17,
//                                                       0.6 eps relative to |a'| ~ 1/3),
// and above it from a = atan(r)/r and a' = (1/(1 + rho) - a) / (2 rho)   (= (r/(1+r^2) - theta) / (2 r^3),
// from dtheta/dr = 1/(1 + r^2)). The direct a is accurate to a few ulps for every r > 0; the direct a'
// cancels (1/(1+rho) - a ~ -2 rho/3, from terms ~1), a relative error ~(3/2) eps / rho. rho0 is the largest
// round value at which the series are exact to double rounding (5 rho0^4/11 <= eps/3 gives
// rho0 <= 1.1e-4), and at rho0 the direct a' errs by ~3e-12 relative; a' only reaches the Jacobian
// multiplied by a term <= 2 rho (below), so its contribution to d(xd, yd)/d(u, v) ~ I errs by ~eps either
// side of rho0. The same threshold serves float (direct a' off by ~2e-3 relative at rho0, again ~eps_float
// in the Jacobian). On the axis this gives g = 1 exactly, and for r <= DBL_EPSILON g rounds to 1 (it is
// 1 + (k1 - 1/3) rho + O(rho^2), rho <= 5e-32), i.e. COLMAP's undistorted branch bit for bit, while the
// derivatives stay those of the smooth model instead of a branch's.
//
// Analytic Jacobian (chain rule; A = dx/dcam 2 x 14 row-major, B = dx/dX 2 x 3):
//   intrinsics:   dx/dfx = xd, dy/dfy = yd, dx/dcx = dy/dcy = 1, the other four zero;
//   distortion:   dx/dkappa = fx d(xd)/dkappa, dy/dkappa = fy d(yd)/dkappa, kappa the 4 distortion terms:
//     OPENCV:   d(xd)/d(k1, k2, p1, p2) = (u rho, u rho^2, 2 u v, rho + 2 u^2),
//               d(yd)/d(k1, k2, p1, p2) = (v rho, v rho^2, rho + 2 v^2, 2 u v);
//     FISHEYE:  d(xd)/dk_i = u a theta^(2i),  d(yd)/dk_i = v a theta^(2i)   (i = 1..4);
//   M = d(xd, yd)/d(u, v):
//     OPENCV (radial' = k1 + 2 k2 rho):
//       M00 = 1 + radial + 2 u^2 radial' + 2 p1 v + 6 p2 u,   M11 = 1 + radial + 2 v^2 radial' + 2 p2 u + 6 p1 v,
//       M01 = M10 = 2 u v radial' + 2 p1 u + 2 p2 v;
//     FISHEYE (g' = dg/drho = a' P + a P'(theta^2) dtheta^2/drho,  dtheta^2/drho = a (a + 2 rho a')):
//       M = g I + 2 g' [u v]^T [u v];
//   d(u, v)/dXc = (1/Xc_z) [[1, 0, -u], [0, 1, -v]],
//   D = dx/dXc = diag(fx, fy) M d(u, v)/dXc                                      (2x3),
//   dx/dt = D,   B = dx/dX = D R,
//   dx/dw = D (-[R X]x J_l(w))   since R(w + d) X = exp([J_l d]x) R X ~ R X - [R X]x J_l d (as jacobian.hpp).
// R and J_l come from camera_frame (jacobian.hpp) once per camera; -[R X]x J_l is its rotation_lever.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/sba/camera_model.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

constexpr int kOpencvCnp = 14;  // parameters of an OPENCV or OPENCV_FISHEYE camera

// The point in the camera frame: q = R X, Xc = q + t; returns u = Xc_x / Xc_z, v = Xc_y / Xc_z and
// iz = 1 / Xc_z.
template <class T>
inline void opencv_camera_point(const T cam[kOpencvCnp], const T R[9], const T X[kPnp], T q[3], T& u, T& v,
                                T& iz) {
  T P[3];
OpencvRotate:
  for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
    q[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2];
    P[r] = q[r] + cam[3 + r];
  }
  iz = T(1) / P[2];
  u = P[0] * iz;
  v = P[1] * iz;
}

// OPENCV's radial-tangential distortion, k = (k1, k2, p1, p2).
struct OpencvDistortion {
  // (xd, yd) = (u + du, v + dv).
  template <class T>
  static void distort(const T k[4], T u, T v, T& xd, T& yd) {
    const T uv = u * v;
    const T u2 = u * u, v2 = v * v;
    const T rho = u2 + v2;
    const T radial = k[0] * rho + k[1] * rho * rho;
    xd = u + (u * radial + T(2) * k[2] * uv + k[3] * (rho + T(2) * u2));
    yd = v + (v * radial + T(2) * k[3] * uv + k[2] * (rho + T(2) * v2));
  }
  // Also M = d(xd, yd)/d(u, v) (2x2 row-major) and K = d(xd, yd)/dk (2x4 row-major).
  template <class T>
  static void distort_jacobian(const T k[4], T u, T v, T& xd, T& yd, T M[4], T K[8]) {
    distort(k, u, v, xd, yd);
    const T uv = u * v;
    const T u2 = u * u, v2 = v * v;
    const T rho = u2 + v2;
    const T radial = k[0] * rho + k[1] * rho * rho;
    const T dradial = k[0] + T(2) * k[1] * rho;
    const T one = T(1) + radial;
    M[0] = one + T(2) * u2 * dradial + T(2) * k[2] * v + T(6) * k[3] * u;
    M[1] = T(2) * uv * dradial + T(2) * k[2] * u + T(2) * k[3] * v;
    M[2] = M[1];
    M[3] = one + T(2) * v2 * dradial + T(2) * k[3] * u + T(6) * k[2] * v;
    K[0] = u * rho;
    K[1] = u * rho * rho;
    K[2] = T(2) * uv;
    K[3] = rho + T(2) * u2;
    K[4] = v * rho;
    K[5] = v * rho * rho;
    K[6] = rho + T(2) * v2;
    K[7] = T(2) * uv;
  }
};

// a = theta / r and da = d a / d rho for theta = atan(r), rho = r^2 (series below rho0, header comment).
template <class T>
inline void fisheye_theta_over_r(T rho, T& a, T& da) {
  if (rho < T(1e-4)) {
    a = T(1) + rho * (T(-1) / T(3) + rho * (T(1) / T(5) + rho * (T(-1) / T(7) + rho * (T(1) / T(9)))));
    da = T(-1) / T(3) + rho * (T(2) / T(5) + rho * (T(-3) / T(7) + rho * (T(4) / T(9))));
  } else {
    const T r = hls_sqrt(rho);
    a = hls_atan(r) / r;
    da = (T(1) / (T(1) + rho) - a) / (T(2) * rho);
  }
}

// OPENCV_FISHEYE's equidistant projection with its distortion, k = (k1, k2, k3, k4).
struct OpencvFisheyeDistortion {
  // (xd, yd) = (u, v) thetad / r.
  template <class T>
  static void distort(const T k[4], T u, T v, T& xd, T& yd) {
    const T rho = u * u + v * v;
    T a, da;
    fisheye_theta_over_r(rho, a, da);
    const T th2 = a * a * rho;
    const T g = a * (T(1) + th2 * (k[0] + th2 * (k[1] + th2 * (k[2] + th2 * k[3]))));
    xd = u * g;
    yd = v * g;
  }
  // Also M = d(xd, yd)/d(u, v) (2x2 row-major) and K = d(xd, yd)/dk (2x4 row-major).
  template <class T>
  static void distort_jacobian(const T k[4], T u, T v, T& xd, T& yd, T M[4], T K[8]) {
    const T rho = u * u + v * v;
    T a, da;
    fisheye_theta_over_r(rho, a, da);
    const T th2 = a * a * rho;
    const T poly = T(1) + th2 * (k[0] + th2 * (k[1] + th2 * (k[2] + th2 * k[3])));
    const T dpoly = k[0] + th2 * (T(2) * k[1] + th2 * (T(3) * k[2] + th2 * (T(4) * k[3])));
    const T g = a * poly;
    xd = u * g;
    yd = v * g;
    const T dth2 = a * (a + T(2) * rho * da);
    const T dg2 = T(2) * (da * poly + a * dpoly * dth2);  // 2 g'
    M[0] = g + dg2 * u * u;
    M[1] = dg2 * u * v;
    M[2] = M[1];
    M[3] = g + dg2 * v * v;
    // d(xd)/dk_i = u a theta^(2i)
    const T au = a * u, av = a * v;
    T p = th2;
FisheyeDistortionParams:
    for (int i = 0; i < 4; ++i) {
#pragma HLS UNROLL
      K[i] = au * p;
      K[4 + i] = av * p;
      p = p * th2;
    }
  }
};

// The camera model (jacobian.hpp's interface) for a distortion above.
template <class Distortion>
struct OpencvCameraModel {
  static constexpr int kParams = kOpencvCnp;
  template <class T>
  using Frame = CameraFrame<T>;

  template <class T>
  static void frame(const T cam[kParams], Frame<T>& fr) {
    camera_frame(cam, fr);
  }

  // The projection given the rotation matrix R (frame.R, or recomputed by project_point).
  template <class T>
  static void project_rotated(const T cam[kParams], const T R[9], const T X[kPnp], T x[kMnp]) {
    T q[3], u, v, iz, xd, yd;
    opencv_camera_point(cam, R, X, q, u, v, iz);
    Distortion::distort(cam + 10, u, v, xd, yd);
    x[0] = cam[6] * xd + cam[8];
    x[1] = cam[7] * yd + cam[9];
  }

  template <class T>
  static void project(const T cam[kParams], const Frame<T>& fr, const T X[kPnp], T x[kMnp]) {
    project_rotated(cam, fr.R, X, x);
  }

  template <class T>
  static void blocks(const T cam[kParams], const Frame<T>& fr, const T X[kPnp], T A[kMnp * kParams],
                     T B[kBBlock]) {
    T q[3], u, v, iz, xd, yd, M[4], K[8];
    opencv_camera_point(cam, fr.R, X, q, u, v, iz);
    Distortion::distort_jacobian(cam + 10, u, v, xd, yd, M, K);
    const T f[2] = {cam[6], cam[7]};
    const T d[2] = {xd, yd};
    T GJ[9];
    rotation_lever(q, fr.Jl, GJ);
  OpencvJacobianRows:
    for (int r = 0; r < 2; ++r) {
#pragma HLS UNROLL
      // row r of D = diag(f) M d(u, v)/dXc
      const T n0 = f[r] * M[2 * r], n1 = f[r] * M[2 * r + 1];
      const T D[3] = {n0 * iz, n1 * iz, -(n0 * u + n1 * v) * iz};
      T* a = A + kParams * r;
    OpencvJacobianCols:
      for (int s = 0; s < 3; ++s) {
#pragma HLS UNROLL
        a[s] = D[0] * GJ[s] + D[1] * GJ[3 + s] + D[2] * GJ[6 + s];
        a[3 + s] = D[s];
        B[3 * r + s] = D[0] * fr.R[s] + D[1] * fr.R[3 + s] + D[2] * fr.R[6 + s];
      }
    OpencvJacobianIntrinsics:
      for (int s = 0; s < 2; ++s) {
#pragma HLS UNROLL
        a[6 + s] = s == r ? d[r] : T(0);
        a[8 + s] = s == r ? T(1) : T(0);
      }
    OpencvJacobianDistortion:
      for (int s = 0; s < 4; ++s) {
#pragma HLS UNROLL
        a[10 + s] = f[r] * K[4 * r + s];
      }
    }
  }

  // A lone observation: R from cam (the same R, bit for bit, as frame computes), J_l not needed.
  template <class T>
  static void project_point(const T cam[kParams], const T X[kPnp], T x[kMnp]) {
    T a, b, c, R[9];
    rotation_coefficients(cam, a, b, c);
    rotation_matrix(cam, a, b, R);
    project_rotated(cam, R, X, x);
  }
};

// COLMAP OPENCV: pinhole with radial (k1, k2) and tangential (p1, p2) distortion.
struct OpencvCamera : OpencvCameraModel<OpencvDistortion> {};

// COLMAP OPENCV_FISHEYE: equidistant fisheye with radial distortion of the angle (k1 .. k4).
struct OpencvFisheyeCamera : OpencvCameraModel<OpencvFisheyeDistortion> {};

}  // namespace sba
}  // namespace lmhls
