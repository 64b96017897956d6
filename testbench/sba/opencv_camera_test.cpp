// COLMAP's OPENCV and OPENCV_FISHEYE camera models (hls/sba/opencv_camera.hpp): the analytic A and B against
// central differences of project_point, project against project_point to the bit, the projection against a
// reference written here from COLMAP's formulas with an Eigen AngleAxis rotation, the no-distortion limits,
// the fisheye on and next to its optical axis and across its series threshold, and COLMAP's +z convention.
//
// Tolerance of a central difference. For a step h along parameter v,
//   (x(v + h) - x(v - h)) / (2h) = x'(v) + h^2 x'''(xi) / 6,
// and each evaluation of x carries a rounding error <= c eps S (S: rounding_scale below), which the
// quotient turns into <= c eps S / h. With the steps of the kernels' finite-difference mode,
// h = h_rel max(|v|, 1), the error of column k is bounded by
//   C3 max|block| h_k^2 / 6 + 4 eps S / h_k,
// where C3 bounds |x'''| / max|block| over the scene: x is linear in fx, fy, cx, cy and the four distortion
// terms (x''' = 0); through Xc it is a rational function whose third derivative along t, X or w is at most
// ~6 (|dXc/dv| / Xc_z)^2 times its first, |dXc/dv| <= |X| + |t| (rotations) and 1 (t, X), and the
// distortion's own curvature at most doubles that: C3 = 12 (1 + (|X| + |t|) / Xc_z)^2. The analytic block,
// in double, adds rounding ~eps_d max|block| (16 eps_d max|block| allowed). h_rel = eps^(1/3) balances the
// two terms (h^3 ~ eps); in long double (eps 1.1e-19, h_rel 4.8e-7) the bound is ~1e-9 max|block| and the
// differences are a reference for the double analytic blocks well below their own tolerance of the
// double differences (eps 2.2e-16, h_rel 6.1e-6, ~1e-6 max|block|), which the test checks as well.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>

#include "hls/sba/opencv_camera.hpp"

namespace lmhls::sba {
namespace {

constexpr int kP = kOpencvCnp;
using LD = long double;
using Mat3L = Eigen::Matrix<LD, 3, 3>;
using Vec3L = Eigen::Matrix<LD, 3, 1>;

template <class Camera>
constexpr bool kFisheye = std::is_same<Camera, OpencvFisheyeCamera>::value;

// Rotation matrix of angle-axis w from Eigen (independent of camera_model.hpp's Rodrigues).
Mat3L eigen_rotation(const double w[3]) {
  const Vec3L wv(w[0], w[1], w[2]);
  const LD angle = wv.norm();
  if (angle == 0) return Mat3L::Identity();
  return Eigen::AngleAxis<LD>(angle, wv / angle).toRotationMatrix();
}

// The camera-frame point Xc = R X + t in long double.
Vec3L camera_point(const double cam[kP], const double X[3]) {
  return eigen_rotation(cam) * Vec3L(X[0], X[1], X[2]) + Vec3L(cam[3], cam[4], cam[5]);
}

// COLMAP's distortion (OpenCVCameraModel::Distortion; OpenCVFisheyeCameraModel::Distortion of
// base/camera_models.h, whose r > DBL_EPSILON branch models.h keeps in FisheyeFromNormal), written out.
template <class Camera>
void colmap_distortion(const double k[4], LD u, LD v, LD& du, LD& dv) {
  if (kFisheye<Camera>) {
    const LD r = std::sqrt(u * u + v * v);
    if (r > LD(std::numeric_limits<double>::epsilon())) {
      const LD theta = std::atan(r);
      const LD theta2 = theta * theta, theta4 = theta2 * theta2, theta6 = theta4 * theta2, theta8 = theta4 * theta4;
      const LD thetad = theta * (1 + k[0] * theta2 + k[1] * theta4 + k[2] * theta6 + k[3] * theta8);
      du = u * thetad / r - u;
      dv = v * thetad / r - v;
    } else {
      du = 0;
      dv = 0;
    }
  } else {
    const LD u2 = u * u, uv = u * v, v2 = v * v, r2 = u2 + v2;
    const LD radial = k[0] * r2 + k[1] * r2 * r2;
    du = u * radial + 2 * k[2] * uv + k[3] * (r2 + 2 * u2);
    dv = v * radial + 2 * k[3] * uv + k[2] * (r2 + 2 * v2);
  }
}

// COLMAP's ImgFromCam in long double, rotation from Eigen.
template <class Camera>
void reference_project(const double cam[kP], const double X[3], LD x[2]) {
  const Vec3L P = camera_point(cam, X);
  const LD u = P(0) / P(2), v = P(1) / P(2);
  LD du, dv;
  colmap_distortion<Camera>(cam + 10, u, v, du, dv);
  x[0] = cam[6] * (u + du) + cam[8];
  x[1] = cam[7] * (v + dv) + cam[9];
}

// What one evaluation's rounding scales with: Xc = R X + t is rounded relative to |X| + |t|, which
// (u, v) = Xc_xy / Xc_z turns into (1 + |u| + |v|) (|X| + |t|) / Xc_z, then times f and |M| <= 2; plus the
// rounding of f xd + c.
double rounding_scale(const double cam[kP], const double X[3]) {
  const Vec3L P = camera_point(cam, X);
  const LD u = P(0) / P(2), v = P(1) / P(2);
  const LD lever = std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]) +
                   std::sqrt(cam[3] * cam[3] + cam[4] * cam[4] + cam[5] * cam[5]);
  const LD fmax = std::max(std::fabs(cam[6]), std::fabs(cam[7]));
  const LD cmax = std::max(std::fabs(cam[8]), std::fabs(cam[9]));
  return double(fmax * 2 * (1 + std::fabs(u) + std::fabs(v)) * lever / P(2) + fmax * 2 * (std::fabs(u) + std::fabs(v)) +
                cmax);
}

// C3 of the header comment.
double third_derivative_ratio(const double cam[kP], const double X[3]) {
  const Vec3L P = camera_point(cam, X);
  const LD lever = std::sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]) +
                   std::sqrt(cam[3] * cam[3] + cam[4] * cam[4] + cam[5] * cam[5]);
  const LD l = 1 + lever / P(2);
  return double(12 * l * l);
}

struct Scene {
  double cam[kP];
  double X[3];
};

// Rotation angle up to 1 rad about a random axis, |t_k| <= 2, fx, fy in [500, 1500], cx, cy in [300, 700], the
// point in front at Xc_z in [2, 10] with |u|, |v| <= 0.6 (OPENCV) or 1.2 (fisheye, up to ~60 degrees off-axis).
template <class Camera>
Scene random_scene(std::mt19937_64& rng) {
  auto uni = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::normal_distribution<double> normal;
  Scene s;
  Vec3L axis(normal(rng), normal(rng), normal(rng));
  axis.normalize();
  const double angle = uni(0, 1);
  for (int k = 0; k < 3; ++k) s.cam[k] = double(angle * axis(k));
  for (int k = 3; k < 6; ++k) s.cam[k] = uni(-2, 2);
  s.cam[6] = uni(500, 1500);
  s.cam[7] = uni(500, 1500);
  s.cam[8] = uni(300, 700);
  s.cam[9] = uni(300, 700);
  if (kFisheye<Camera>) {
    s.cam[10] = uni(-0.1, 0.1);
    s.cam[11] = uni(-0.05, 0.05);
    s.cam[12] = uni(-0.01, 0.01);
    s.cam[13] = uni(-0.01, 0.01);
  } else {
    s.cam[10] = uni(-0.3, 0.3);
    s.cam[11] = uni(-0.1, 0.1);
    s.cam[12] = uni(-0.01, 0.01);
    s.cam[13] = uni(-0.01, 0.01);
  }
  const double lim = kFisheye<Camera> ? 1.2 : 0.6;
  const double z = uni(2, 10);
  const Vec3L xc(uni(-lim, lim) * z, uni(-lim, lim) * z, z);
  const Vec3L X = eigen_rotation(s.cam).transpose() * (xc - Vec3L(s.cam[3], s.cam[4], s.cam[5]));
  for (int k = 0; k < 3; ++k) s.X[k] = double(X(k));
  return s;
}

// Central differences of Camera::project_point in precision F, steps h_rel max(|v|, 1) as the kernels'
// finite-difference mode (the step made exact: h = (v + h) - v). hA, hB: the steps taken.
template <class Camera, class F>
void central_differences(const double cam[kP], const double X[3], F A[2 * kP], F B[6], F hA[kP], F hB[3]) {
  const F h_rel = std::cbrt(std::numeric_limits<F>::epsilon());
  F c[kP], p[3];
  for (int k = 0; k < kP; ++k) c[k] = cam[k];
  for (int k = 0; k < 3; ++k) p[k] = X[k];
  auto diff = [&](F* v, int k, F& h, F d[2]) {
    const F base = v[k];
    volatile F up = base + h_rel * std::max(std::fabs(base), F(1));
    h = up - base;
    F plus[2], minus[2];
    v[k] = base + h;
    Camera::project_point(c, p, plus);
    v[k] = base - h;
    Camera::project_point(c, p, minus);
    v[k] = base;
    d[0] = (plus[0] - minus[0]) / (2 * h);
    d[1] = (plus[1] - minus[1]) / (2 * h);
  };
  for (int k = 0; k < kP; ++k) {
    F d[2];
    diff(c, k, hA[k], d);
    A[k] = d[0];
    A[kP + k] = d[1];
  }
  for (int k = 0; k < 3; ++k) {
    F d[2];
    diff(p, k, hB[k], d);
    B[k] = d[0];
    B[3 + k] = d[1];
  }
}

template <class Camera>
void analytic_blocks(const double cam[kP], const double X[3], double A[2 * kP], double B[6]) {
  typename Camera::template Frame<double> fr;
  Camera::frame(cam, fr);
  Camera::blocks(cam, fr, X, A, B);
}

double max_abs(const double* v, int n) {
  double m = 0;
  for (int k = 0; k < n; ++k) m = std::max(m, std::fabs(v[k]));
  return m;
}

// The analytic blocks of one scene against central differences in precision F, within the bound of the
// header comment. Returns the largest error relative to max|block| seen (for the log).
template <class Camera, class F>
double check_blocks_against_differences(const double cam[kP], const double X[3], const char* what) {
  double A[2 * kP], B[6];
  analytic_blocks<Camera>(cam, X, A, B);
  F Af[2 * kP], Bf[6], hA[kP], hB[3];
  central_differences<Camera, F>(cam, X, Af, Bf, hA, hB);
  const double eps = double(std::numeric_limits<F>::epsilon());
  const double S = rounding_scale(cam, X), C3 = third_derivative_ratio(cam, X);
  const double eps_d = std::numeric_limits<double>::epsilon();
  double worst = 0;
  auto check = [&](const double* an, const F* fd, const F* h, int cols, const char* block) {
    const double m = max_abs(an, 2 * cols);
    for (int r = 0; r < 2; ++r)
      for (int k = 0; k < cols; ++k) {
        const double hk = double(h[k]);
        const double tol = C3 * m * hk * hk / 6 + 4 * eps * S / hk + 16 * eps_d * m;
        const double err = std::fabs(an[cols * r + k] - double(fd[cols * r + k]));
        EXPECT_LE(err, tol) << what << ": " << block << "(" << r << ", " << k << ") analytic " << an[cols * r + k]
                            << " differences " << double(fd[cols * r + k]) << " max|block| " << m;
        EXPECT_TRUE(std::isfinite(an[cols * r + k])) << what << ": " << block << "(" << r << ", " << k << ")";
        worst = std::max(worst, err / m);
      }
  };
  check(A, Af, hA, kP, "A");
  check(B, Bf, hB, 3, "B");
  return worst;
}

template <class Camera>
class OpencvModels : public ::testing::Test {};
using Models = ::testing::Types<OpencvCamera, OpencvFisheyeCamera>;
TYPED_TEST_SUITE(OpencvModels, Models);

constexpr int kScenes = 200;

TYPED_TEST(OpencvModels, Has14ParametersAndTheInterface) {
  static_assert(TypeParam::kParams == 14, "COLMAP's 8 intrinsics after BAL's 6 pose parameters");
  static_assert(std::is_same<typename TypeParam::template Frame<double>, CameraFrame<double>>::value, "");
}

TYPED_TEST(OpencvModels, AMatchesCentralDifferences) {
  std::mt19937_64 rng(20240611);
  double worst_ld = 0, worst_d = 0;
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = random_scene<TypeParam>(rng);
    worst_ld = std::max(worst_ld, check_blocks_against_differences<TypeParam, LD>(s.cam, s.X, "long double"));
    worst_d = std::max(worst_d, check_blocks_against_differences<TypeParam, double>(s.cam, s.X, "double"));
    if (::testing::Test::HasFailure()) break;
  }
  // The long double differences are a reference far tighter than the double ones.
  EXPECT_LT(worst_ld, 1e-9);
  EXPECT_LT(worst_d, 1e-5);
  ::testing::Test::RecordProperty("worst_long_double", ::testing::PrintToString(worst_ld));
  ::testing::Test::RecordProperty("worst_double", ::testing::PrintToString(worst_d));
}

// B = dx/dX on its own: a point moved (the camera fixed) against the differences in the point only, and
// B = dx/dt R (a point moved by d is Xc moved by R d), which ties B to the t columns of A.
TYPED_TEST(OpencvModels, BMatchesCentralDifferences) {
  std::mt19937_64 rng(977);
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = random_scene<TypeParam>(rng);
    double A[2 * kP], B[6];
    analytic_blocks<TypeParam>(s.cam, s.X, A, B);
    LD Af[2 * kP], Bf[6], hA[kP], hB[3];
    central_differences<TypeParam, LD>(s.cam, s.X, Af, Bf, hA, hB);
    const double m = max_abs(B, 6);
    const double eps = double(std::numeric_limits<LD>::epsilon()), eps_d = std::numeric_limits<double>::epsilon();
    const double S = rounding_scale(s.cam, s.X), C3 = third_derivative_ratio(s.cam, s.X);
    const Mat3L R = eigen_rotation(s.cam);
    for (int r = 0; r < 2; ++r)
      for (int k = 0; k < 3; ++k) {
        const double h = double(hB[k]);
        EXPECT_LE(std::fabs(B[3 * r + k] - double(Bf[3 * r + k])), C3 * m * h * h / 6 + 4 * eps * S / h + 16 * eps_d * m)
            << "scene " << i << " B(" << r << ", " << k << ")";
        LD chained = 0;
        for (int q = 0; q < 3; ++q) chained += LD(A[kP * r + 3 + q]) * R(q, k);
        EXPECT_NEAR(B[3 * r + k], double(chained), 16 * eps_d * max_abs(A + 3, 3) + 16 * eps_d * max_abs(A + kP + 3, 3))
            << "scene " << i << " B(" << r << ", " << k << ") != (dx/dt R)";
      }
    if (::testing::Test::HasFailure()) break;
  }
}

template <class T>
void expect_same_bits(const T* a, const T* b, int n, const char* what) {
  for (int k = 0; k < n; ++k) EXPECT_EQ(0, std::memcmp(&a[k], &b[k], sizeof(T))) << what << "[" << k << "] " << a[k] << " vs " << b[k];
}

TYPED_TEST(OpencvModels, ProjectEqualsProjectPointBitForBit) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = random_scene<TypeParam>(rng);
    typename TypeParam::template Frame<double> fr;
    TypeParam::frame(s.cam, fr);
    double x1[2], x2[2];
    TypeParam::project(s.cam, fr, s.X, x1);
    TypeParam::project_point(s.cam, s.X, x2);
    expect_same_bits(x1, x2, 2, "double x");
    float cf[kP], Xf[3], y1[2], y2[2];
    for (int k = 0; k < kP; ++k) cf[k] = float(s.cam[k]);
    for (int k = 0; k < 3; ++k) Xf[k] = float(s.X[k]);
    typename TypeParam::template Frame<float> ff;
    TypeParam::frame(cf, ff);
    TypeParam::project(cf, ff, Xf, y1);
    TypeParam::project_point(cf, Xf, y2);
    expect_same_bits(y1, y2, 2, "float x");
  }
}

// Against COLMAP's formulas in long double with an Eigen AngleAxis rotation: within a few ulps of the
// rounding scale of the evaluation (|x| itself can be near 0 when f u ~ -c, so relative to that scale).
TYPED_TEST(OpencvModels, MatchesColmapFormulasWithEigenRotation) {
  std::mt19937_64 rng(31337);
  const double eps_d = std::numeric_limits<double>::epsilon();
  double worst_ulps = 0;
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = random_scene<TypeParam>(rng);
    double x[2];
    TypeParam::project_point(s.cam, s.X, x);
    LD ref[2];
    reference_project<TypeParam>(s.cam, s.X, ref);
    const double S = rounding_scale(s.cam, s.X);
    for (int r = 0; r < 2; ++r) {
      const double err = double(std::fabs(LD(x[r]) - ref[r]));
      EXPECT_LE(err, 4 * eps_d * S) << "scene " << i << " row " << r;
      worst_ulps = std::max(worst_ulps, err / (eps_d * S));
    }
  }
  ::testing::Test::RecordProperty("worst_ulps_of_scale", ::testing::PrintToString(worst_ulps));
}

// COLMAP's convention: +z forward, no sign flip. A point straight ahead projects onto the principal point,
// one to the right (+x) and below (+y) of the axis onto larger x and y. BAL's p = -P / P_z would mirror it.
TYPED_TEST(OpencvModels, PlusZConventionNotBal) {
  double cam[kP] = {0, 0, 0, 0, 0, 0, 800, 900, 320, 240, 0.01, 0.001, 0.001, 0.001};
  const double ahead[3] = {0, 0, 5};
  double x[2];
  TypeParam::project_point(cam, ahead, x);
  EXPECT_EQ(x[0], 320.0);
  EXPECT_EQ(x[1], 240.0);
  const double right_below[3] = {0.5, 0.25, 5};
  TypeParam::project_point(cam, right_below, x);
  EXPECT_GT(x[0], 320.0 + 800 * 0.09);
  EXPECT_LT(x[0], 320.0 + 800 * 0.11);
  EXPECT_GT(x[1], 240.0 + 900 * 0.04);
  EXPECT_LT(x[1], 240.0 + 900 * 0.06);
  // The same with a camera turned 90 degrees about y (camera z along world -x), and the translation.
  const double quarter = std::acos(-1.0) / 2;
  double turned[kP] = {0, quarter, 0, 0.1, -0.2, 1, 800, 900, 320, 240, 0.01, 0.001, 0.001, 0.001};
  // R(y, 90) maps world (-4, 0, 0) to (0, 0, 4): Xc = (0.1, -0.2, 5).
  const double world[3] = {-4, 0, 0};
  TypeParam::project_point(turned, world, x);
  EXPECT_GT(x[0], 320.0 + 800 * 0.015);
  EXPECT_LT(x[1], 240.0 - 900 * 0.035);
  // Dx/dt_x > 0 and dx/dt_z < 0 for a point right of the axis (it approaches the axis as z grows).
  double A[2 * kP], B[6];
  analytic_blocks<TypeParam>(cam, right_below, A, B);
  EXPECT_GT(A[3], 0);
  EXPECT_LT(A[5], 0);
  EXPECT_GT(A[kP + 4], 0);
}

// float instantiations (the float kernels') against the double ones on the same (float) inputs: the same
// formulas, so rounding ~eps_f times the scales of the double comparisons above: 2 eps_f S for x, and with
// the lever l = 1 + (|X| + |t|) / Xc_z (<= ~5 here) that amplifies the rounding of R X + t, 8 l eps_f max|B|
// for B and 8 l^2 eps_f max|A| for A (once more through the rotation columns, -[R X]x J_l). The float
// fisheye's direct a' (relative error ~2e-3 at rho0) is inside this, as the header comment argues. Over
// 5000 scenes the largest errors were below 1/3 of these bounds.
TYPED_TEST(OpencvModels, FloatInstantiationAgreesWithDouble) {
  std::mt19937_64 rng(99);
  const double eps_f = std::numeric_limits<float>::epsilon();
  for (int i = 0; i < kScenes; ++i) {
    Scene s = random_scene<TypeParam>(rng);
    float cf[kP], Xf[3];
    for (int k = 0; k < kP; ++k) cf[k] = float(s.cam[k]);
    for (int k = 0; k < 3; ++k) Xf[k] = float(s.X[k]);
    for (int k = 0; k < kP; ++k) s.cam[k] = cf[k];  // the same (rounded) inputs in both precisions
    for (int k = 0; k < 3; ++k) s.X[k] = Xf[k];
    double x[2], A[2 * kP], B[6];
    float y[2], Ag[2 * kP], Bg[6];
    TypeParam::project_point(s.cam, s.X, x);
    TypeParam::project_point(cf, Xf, y);
    analytic_blocks<TypeParam>(s.cam, s.X, A, B);
    typename TypeParam::template Frame<float> ff;
    TypeParam::frame(cf, ff);
    TypeParam::blocks(cf, ff, Xf, Ag, Bg);
    const double S = rounding_scale(s.cam, s.X), l = std::sqrt(third_derivative_ratio(s.cam, s.X) / 12);
    for (int r = 0; r < 2; ++r) EXPECT_NEAR(y[r], x[r], 2 * eps_f * S) << "scene " << i;
    const double mA = max_abs(A, 2 * kP), mB = max_abs(B, 6);
    for (int k = 0; k < 2 * kP; ++k) EXPECT_NEAR(Ag[k], A[k], 8 * l * l * eps_f * mA) << "scene " << i << " A " << k;
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(Bg[k], B[k], 8 * l * eps_f * mB) << "scene " << i << " B " << k;
    if (::testing::Test::HasFailure()) break;
  }
}

// With no distortion OPENCV is the pinhole x = fx u + cx.
TEST(OpencvCameraModel, ZeroDistortionIsPinhole) {
  std::mt19937_64 rng(8);
  const double eps_d = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < kScenes; ++i) {
    Scene s = random_scene<OpencvCamera>(rng);
    for (int k = 10; k < kP; ++k) s.cam[k] = 0;
    double x[2];
    OpencvCamera::project_point(s.cam, s.X, x);
    const Vec3L P = camera_point(s.cam, s.X);
    const LD pin[2] = {s.cam[6] * (P(0) / P(2)) + s.cam[8], s.cam[7] * (P(1) / P(2)) + s.cam[9]};
    const double S = rounding_scale(s.cam, s.X);
    for (int r = 0; r < 2; ++r) EXPECT_LE(double(std::fabs(x[r] - pin[r])), 4 * eps_d * S) << "scene " << i;
  }
}

// OPENCV_FISHEYE without distortion is not the pinhole but the equidistant projection (COLMAP's
// FisheyeFromNormal: (u, v) theta / r, theta = atan(r)); it meets the pinhole only near the axis, where
// theta / r = 1 - r^2/3 + O(r^4).
TEST(OpencvFisheyeModel, ZeroDistortionIsEquidistant) {
  std::mt19937_64 rng(9);
  const double eps_d = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < kScenes; ++i) {
    Scene s = random_scene<OpencvFisheyeCamera>(rng);
    for (int k = 10; k < kP; ++k) s.cam[k] = 0;
    double x[2];
    OpencvFisheyeCamera::project_point(s.cam, s.X, x);
    const Vec3L P = camera_point(s.cam, s.X);
    const LD u = P(0) / P(2), v = P(1) / P(2), r = std::sqrt(u * u + v * v);
    const LD scale = std::atan(r) / r;
    const LD eq[2] = {s.cam[6] * u * scale + s.cam[8], s.cam[7] * v * scale + s.cam[9]};
    const double S = rounding_scale(s.cam, s.X);
    for (int rr = 0; rr < 2; ++rr) EXPECT_LE(double(std::fabs(x[rr] - eq[rr])), 4 * eps_d * S) << "scene " << i;
  }
  // Near the axis: within fx |u| r^2 / 3 of the pinhole; far from it, pixels away.
  const double cam[kP] = {0.1, -0.2, 0.05, 0.3, 0.1, 0.5, 1000, 1000, 500, 400, 0, 0, 0, 0};
  const Mat3L R = eigen_rotation(cam);
  for (const double off : {1e-3, 0.5}) {
    const Vec3L xc(off * 4, -off * 2, 4);
    const Vec3L X = R.transpose() * (xc - Vec3L(cam[3], cam[4], cam[5]));
    const double Xd[3] = {double(X(0)), double(X(1)), double(X(2))};
    double x[2];
    OpencvFisheyeCamera::project_point(cam, Xd, x);
    const double u = off, r2 = off * off * 1.25;  // v = -u/2
    const double gap = std::fabs(x[0] - (1000 * u + 500));
    EXPECT_NEAR(gap, 1000 * u * r2 / 3, 1000 * u * r2 * r2 / 5 + 1e-9) << "off " << off;
  }
}

// a = theta / r and its derivative a' by rho against long double references (direct formulas in long
// double above 1e-2, a 20-term series below), both sides of the series threshold rho0 = 1e-4 and down to
// the axis: a within a few ulps; a' within a few ulps below rho0 and (3/2) eps / rho (the cancellation of
// the direct form, header comment) above.
TEST(OpencvFisheyeModel, ThetaOverRSeriesAndDirect) {
  const double eps_d = std::numeric_limits<double>::epsilon();
  auto reference = [](LD rho, LD& a, LD& da) {
    if (rho > LD(1e-2)) {
      const LD r = std::sqrt(rho);
      a = std::atan(r) / r;
      da = (1 / (1 + rho) - a) / (2 * rho);
    } else {
      a = 0;
      da = 0;
      LD p = 1;
      for (int n = 0; n < 20; ++n) {
        const LD sign = n % 2 ? -1 : 1;
        a += sign * p / (2 * n + 1);
        if (n + 1 < 20) da += -sign * (n + 1) * p / (2 * n + 3);
        p *= rho;
      }
    }
  };
  for (double rho : {0.0, 1e-30, 1e-18, 1e-12, 1e-8, 5e-5, 0.99999999e-4, 1e-4, 1.00000001e-4, 3e-4, 1e-3, 0.01, 0.3,
                     1.0, 4.0}) {
    double a, da;
    fisheye_theta_over_r(rho, a, da);
    LD ra, rda;
    reference(rho, ra, rda);
    EXPECT_LE(std::fabs(a - ra), 4 * eps_d * std::fabs(ra)) << "rho " << rho;
    const double tol_da = rho < 1e-4 ? 4 * eps_d * double(std::fabs(rda)) : 4 * eps_d * double(std::fabs(rda)) + 2 * eps_d / rho;
    EXPECT_LE(double(std::fabs(da - rda)), tol_da) << "rho " << rho;
  }
  // Continuous across rho0: the two branches within the direct form's error of each other.
  double a_lo, da_lo, a_hi, da_hi;
  fisheye_theta_over_r(std::nextafter(1e-4, 0.0), a_lo, da_lo);
  fisheye_theta_over_r(1e-4, a_hi, da_hi);
  EXPECT_NEAR(a_lo, a_hi, 4 * eps_d);
  EXPECT_NEAR(da_lo, da_hi, 2 * eps_d / 1e-4);
}

// A fisheye camera whose point lies on its optical axis, exactly (rotation about z leaves R's third row and
// column (0, 0, 1)-shaped, so u = v = 0 without rounding), and at r = 1e-9 and across rho0: finite, the
// projection the principal point / COLMAP's, the blocks those of the differences.
TEST(OpencvFisheyeModel, OnAndNearTheOpticalAxis) {
  const double cam[kP] = {0, 0, 0.7, 0, 0, 1, 900, 950, 400, 300, 0.05, -0.01, 0.003, -0.002};
  const double axis_point[3] = {0, 0, 4};
  double x[2];
  OpencvFisheyeCamera::project_point(cam, axis_point, x);
  EXPECT_EQ(x[0], 400.0);
  EXPECT_EQ(x[1], 300.0);
  double A[2 * kP], B[6];
  analytic_blocks<OpencvFisheyeCamera>(cam, axis_point, A, B);
  for (double a : A) EXPECT_TRUE(std::isfinite(a));
  for (double b : B) EXPECT_TRUE(std::isfinite(b));
  // On the axis: dx/dX = f/z (x along x), no dependence on the distortion terms.
  for (int k = 10; k < kP; ++k) {
    EXPECT_EQ(A[k], 0.0);
    EXPECT_EQ(A[kP + k], 0.0);
  }
  check_blocks_against_differences<OpencvFisheyeCamera, LD>(cam, axis_point, "on the axis");
  check_blocks_against_differences<OpencvFisheyeCamera, double>(cam, axis_point, "on the axis, double");

  // r = 1e-9 (the series branch), r = 1e-2 +- (the threshold rho0 = 1e-4), along a diagonal and an axis.
  const double eps_d = std::numeric_limits<double>::epsilon();
  const double plain[kP] = {0.2, -0.1, 0.3, 0.2, -0.3, 1, 900, 950, 400, 300, 0.05, -0.01, 0.003, -0.002};
  const Mat3L R = eigen_rotation(plain);
  for (const double r : {1e-9, 0.99999e-2, 1e-2, 1.00001e-2}) {
    for (const double angle : {0.0, 0.7}) {
      const LD z = 5;
      const Vec3L xc(r * std::cos(angle) * z, r * std::sin(angle) * z, z);
      const Vec3L X = R.transpose() * (xc - Vec3L(plain[3], plain[4], plain[5]));
      const double Xd[3] = {double(X(0)), double(X(1)), double(X(2))};
      OpencvFisheyeCamera::project_point(plain, Xd, x);
      LD ref[2];
      reference_project<OpencvFisheyeCamera>(plain, Xd, ref);
      const double S = rounding_scale(plain, Xd);
      for (int k = 0; k < 2; ++k) {
        EXPECT_TRUE(std::isfinite(x[k]));
        EXPECT_LE(double(std::fabs(x[k] - ref[k])), 4 * eps_d * S) << "r " << r;
      }
      check_blocks_against_differences<OpencvFisheyeCamera, LD>(plain, Xd, "near the axis");
      check_blocks_against_differences<OpencvFisheyeCamera, double>(plain, Xd, "near the axis, double");
    }
  }
}

// The analytic blocks of both models when the distortion terms are zero, and of the fisheye at a large angle
// (r = 3, ~72 degrees): still the differences'.
TEST(OpencvModelsEdge, ZeroDistortionAndWideAngleBlocks) {
  double cam[kP] = {0.4, 0.3, -0.5, 0.5, -0.2, 0.8, 700, 720, 350, 260, 0, 0, 0, 0};
  const double X[3] = {0.7, -0.9, 6};
  check_blocks_against_differences<OpencvCamera, LD>(cam, X, "OPENCV, no distortion");
  check_blocks_against_differences<OpencvFisheyeCamera, LD>(cam, X, "FISHEYE, no distortion");
  cam[10] = 0.02;
  cam[11] = -0.004;
  const Mat3L R = eigen_rotation(cam);
  const Vec3L xc(3 * 0.6 * 2, 3 * 0.8 * 2, 2);
  const Vec3L Xw = R.transpose() * (xc - Vec3L(cam[3], cam[4], cam[5]));
  const double Xd[3] = {double(Xw(0)), double(Xw(1)), double(Xw(2))};
  check_blocks_against_differences<OpencvFisheyeCamera, LD>(cam, Xd, "FISHEYE, r = 3");
}

}  // namespace
}  // namespace lmhls::sba
