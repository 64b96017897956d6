// Algorithm 1, line 3 (seed §3.3): the Jacobian blocks A_ij = d x^_ij / d a_j (2x9) and
// B_ij = d x^_ij / d b_i (2x3) of every observation, stored contiguously in CCS order.
//
// Analytic derivation (x = f r p, p = -P/P_z, P = R X + t, r = 1 + k1 rho + k2 rho^2, rho = |p|^2):
//   dx/dp = f (r I + 2 (k1 + 2 k2 rho) p p^T)                      (2x2)
//   dp/dP = (1/P_z) [[-1, 0, -p_x], [0, -1, -p_y]]                  (2x3)
//   D = dx/dP = dx/dp * dp/dP
//   dx/dt = D,   dx/dX = D R,
//   dx/dw = D * (-[R X]x J_l(w))   since R(w + d) X = exp([J_l d]x) R X ~ R X - [R X]x J_l d,
//   dx/df = r p,   dx/dk1 = f rho p,   dx/dk2 = f rho^2 p.
// Finite-difference mode (the seed computes its blocks by finite differences): central differences
// (truncation O(h^2)) with a step scaled to each parameter, h = eps^(1/3) * max(|v|, 1), which balances
// truncation h^2 against rounding eps/h.
#pragma once

#include <limits>

#include "hls/common/hls_math.hpp"
#include "hls/sba/camera_model.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// What a camera's observations share in the analytic Jacobian: R and J_l depend on the camera alone, so a
// camera tile computes them once (the camera prologue of sba_cycle_model.hpp) and its observations stream.
template <class T>
struct CameraFrame {
  T R[9];   // rotation matrix
  T Jl[9];  // left Jacobian of SO(3) at w
};

template <class T>
inline void camera_frame(const T cam[kCnp], CameraFrame<T>& fr) {
  T a, b, c;
  rotation_coefficients(cam, a, b, c);
  rotation_matrix(cam, a, b, fr.R);
  // J_l = I + b [w]x + c [w]x^2 = (1 - c theta^2) I + b [w]x + c w w^T
  const T* w = cam;
  const T t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
JlRows:
  for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
  JlCols:
    for (int q = 0; q < 3; ++q) {
#pragma HLS UNROLL
      fr.Jl[3 * r + q] = c * w[r] * w[q] + (r == q ? T(1) - c * t2 : T(0));
    }
  }
  fr.Jl[1] -= b * w[2];
  fr.Jl[2] += b * w[1];
  fr.Jl[3] += b * w[2];
  fr.Jl[5] -= b * w[0];
  fr.Jl[6] -= b * w[1];
  fr.Jl[7] += b * w[0];
}

// GJ = -[q]x J_l (3x3 row-major), the derivative of R(w) X with respect to w at q = R X.
template <class T>
inline void rotation_lever(const T q[3], const T Jl[9], T GJ[9]) {
  // -[q]x: rows (0, q2, -q1), (-q2, 0, q0), (q1, -q0, 0)
  const T G[9] = {T(0), q[2], -q[1], -q[2], T(0), q[0], q[1], -q[0], T(0)};
LeverRows:
  for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
  LeverCols:
    for (int s = 0; s < 3; ++s) {
#pragma HLS UNROLL
      GJ[3 * r + s] = G[3 * r] * Jl[s] + G[3 * r + 1] * Jl[3 + s] + G[3 * r + 2] * Jl[6 + s];
    }
  }
}

// Analytic A (2x9, row-major) and B (2x3) of one observation of the camera whose frame is given; pr is
// left holding the projection they were computed at (x^ = pr.x, as projection_error computes it).
template <class T>
inline void jacobian_blocks_analytic(const T cam[kCnp], const CameraFrame<T>& frame, const T X[kPnp], T A[kABlock],
                                     T B[kBBlock], Projection<T>& pr) {
JacobianCopyR:
  for (int k = 0; k < 9; ++k) {
#pragma HLS UNROLL
    pr.R[k] = frame.R[k];
  }
  project_rotated(cam, X, pr);
  const T f = cam[6], k1 = cam[7], k2 = cam[8];
  const T px = pr.p[0], py = pr.p[1];
  // dx/dp
  const T g = T(2) * (k1 + T(2) * k2 * pr.rho);
  const T m00 = f * (pr.r + g * px * px), m01 = f * g * px * py, m11 = f * (pr.r + g * py * py);
  // D = dx/dp * dp/dP
  const T iz = T(1) / pr.P[2];
  T D[6];
  D[0] = -m00 * iz;
  D[1] = -m01 * iz;
  D[2] = -(m00 * px + m01 * py) * iz;
  D[3] = -m01 * iz;
  D[4] = -m11 * iz;
  D[5] = -(m01 * px + m11 * py) * iz;
  T GJ[9];
  rotation_lever(pr.q, frame.Jl, GJ);
JacobianRows:
  for (int r = 0; r < 2; ++r) {
#pragma HLS UNROLL
    const T* d = D + 3 * r;
  JacobianCols:
    for (int s = 0; s < 3; ++s) {
#pragma HLS UNROLL
      A[9 * r + s] = d[0] * GJ[s] + d[1] * GJ[3 + s] + d[2] * GJ[6 + s];
      A[9 * r + 3 + s] = d[s];
      B[3 * r + s] = d[0] * pr.R[s] + d[1] * pr.R[3 + s] + d[2] * pr.R[6 + s];
    }
  }
  const T rho2 = pr.rho * pr.rho;
  A[6] = pr.r * px;
  A[15] = pr.r * py;
  A[7] = f * pr.rho * px;
  A[16] = f * pr.rho * py;
  A[8] = f * rho2 * px;
  A[17] = f * rho2 * py;
}

template <class T>
inline void jacobian_blocks_analytic(const T cam[kCnp], const CameraFrame<T>& frame, const T X[kPnp], T A[kABlock],
                                     T B[kBBlock]) {
  Projection<T> pr;
  jacobian_blocks_analytic(cam, frame, X, A, B, pr);
}

// The same for a lone observation: its camera's frame computed here.
template <class T>
inline void jacobian_blocks_analytic(const T cam[kCnp], const T X[kPnp], T A[kABlock], T B[kBBlock]) {
  CameraFrame<T> frame;
  camera_frame(cam, frame);
  jacobian_blocks_analytic(cam, frame, X, A, B);
}

// A camera model, as the kernels see it (the BAL model here; opencv_camera.hpp has COLMAP's OPENCV and
// OPENCV_FISHEYE): a struct with
//   kParams                       parameters of one camera (the width of its blocks: A_ij is 2 x kParams)
//   Frame<T>                      what a camera's observations share (computed once per camera tile)
//   frame(cam, fr)                that, from the camera's parameters
//   project(cam, fr, X, x)        the predicted image point x of point X
//   blocks(cam, fr, X, A, B)      the analytic A = dx/dcam (2 x kParams) and B = dx/dX (2 x 3)
//   project_point(cam, X, x)      the prediction of a lone observation (the finite-difference mode's)
// The kernels that read cameras (jacobian, projection_error) take it as a template parameter; the ones
// after them only need its width (the Cnp of camera_blocks.hpp and on).
struct BalCamera {
  static constexpr int kParams = kCnp;
  template <class T>
  using Frame = CameraFrame<T>;
  template <class T>
  static void frame(const T cam[kCnp], Frame<T>& fr) {
    camera_frame(cam, fr);
  }
  template <class T>
  static void project(const T cam[kCnp], const Frame<T>& frame, const T X[kPnp], T x[kMnp]) {
    const T* R = frame.R;
    T P[3];
  BalProjectRotate:
    for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
      P[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2] + cam[3 + r];
    }
    const T inv_z = T(-1) / P[2];
    const T px = P[0] * inv_z;
    const T py = P[1] * inv_z;
    const T rho = px * px + py * py;
    const T fr = cam[6] * (T(1) + rho * (cam[7] + cam[8] * rho));
    x[0] = fr * px;
    x[1] = fr * py;
  }
  template <class T>
  static void blocks(const T cam[kCnp], const Frame<T>& fr, const T X[kPnp], T A[kABlock], T B[kBBlock]) {
    jacobian_blocks_analytic(cam, fr, X, A, B);
  }
  template <class T>
  static void project_point(const T cam[kCnp], const T X[kPnp], T x[kMnp]) {
    sba::project_point(cam, X, x);
  }
};

// d(projection)/d v[k] by central differences with step h_rel max(|v[k]|, 1), where v is the camera cp or
// the point xp that Camera::project_point reads; v[k] is restored.
template <class Camera, class T>
inline void central_difference(T v[], int k, T h_rel, const T cp[], const T xp[kPnp], T d[2]) {
  const T base = v[k];
  const T h = h_rel * hls_max(hls_abs(base), T(1));
  T plus[2], minus[2];
  v[k] = base + h;
  Camera::project_point(cp, xp, plus);
  v[k] = base - h;
  Camera::project_point(cp, xp, minus);
  v[k] = base;
  d[0] = (plus[0] - minus[0]) / (T(2) * h);
  d[1] = (plus[1] - minus[1]) / (T(2) * h);
}

// Central-difference A and B of one observation (the seed's finite-difference mode).
template <class T, class Camera = BalCamera>
inline void jacobian_blocks_fd(const T cam[], const T X[kPnp], T A[], T B[kBBlock]) {
  constexpr int Cnp = Camera::kParams;
  const T h_rel = T(std::cbrt(static_cast<double>(std::numeric_limits<T>::epsilon())));
  T cp[Cnp], xp[kPnp];
FdCopyCamera:
  for (int k = 0; k < Cnp; ++k) cp[k] = cam[k];
FdCopyPoint:
  for (int k = 0; k < kPnp; ++k) xp[k] = X[k];
FdCameraParams:
  for (int k = 0; k < Cnp; ++k) {
    T d[2];
    central_difference<Camera>(cp, k, h_rel, cp, xp, d);
    A[k] = d[0];
    A[Cnp + k] = d[1];
  }
FdPointParams:
  for (int k = 0; k < kPnp; ++k) {
    T d[2];
    central_difference<Camera>(xp, k, h_rel, cp, xp, d);
    B[k] = d[0];
    B[3 + k] = d[1];
  }
}

// A and B for every observation, camera tile by camera tile (the seed's Algorithm 3): the camera's frame
// once per tile, then its observations one per clock. Camera: the model (BalCamera above).
template <class T, int MaxCameras, int MaxPoints, int MaxObs, class Camera = BalCamera>
SbaStatus jacobian(int m, int n, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                   const T cameras[MaxCameras * Camera::kParams], const T points[MaxPoints * kPnp], JacobianMode mode,
                   T A[MaxObs * kMnp * Camera::kParams], T B[MaxObs * kBBlock]) {
  constexpr int Cnp = Camera::kParams, kA = kMnp * Cnp;
  if (m < 0 || m > MaxCameras || n < 0 || n > MaxPoints || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
  bool finite = true;
JacobianCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    typename Camera::template Frame<T> frame;
    Camera::frame(cameras + Cnp * j, frame);
  JacobianObservations:
    for (int o = cam_ptr[j]; o < cam_ptr[j + 1]; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
      T* a = A + kA * o;
      T* b = B + kBBlock * o;
      const T* X = points + kPnp * obs_point[o];
      if (mode == JacobianMode::kAnalytic)
        Camera::blocks(cameras + Cnp * j, frame, X, a, b);
      else
        jacobian_blocks_fd<T, Camera>(cameras + Cnp * j, X, a, b);
      // Every entry tested on its own (exponent compares, no chain of additions through the block).
      bool block_finite = true;
    JacobianFiniteA:
      for (int k = 0; k < kA; ++k) block_finite = block_finite && hls_isfinite(a[k]);
    JacobianFiniteB:
      for (int k = 0; k < kBBlock; ++k) block_finite = block_finite && hls_isfinite(b[k]);
      finite = finite && block_finite;
    }
  }
  return finite ? SbaStatus::kOk : SbaStatus::kNonFinite;
}

}  // namespace sba
}  // namespace lmhls
