// Robust loss (hls/common/robust_loss.hpp, hls/sba/robust_loss.hpp) and the adjuster with it: rho and rho' are Ceres's Huber and Cauchy,
// and with injected gross outliers the robust adjuster reaches the camera accuracy of the least-squares
// solution on the inliers alone, where plain least squares does not.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <vector>

#include "hls/sba/camera_model.hpp"
#include "hls/sba/robust_loss.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"

namespace lmhls::ba {
namespace {

TEST(RobustLoss, ValuesAndDerivativesAreCeresHuberAndCauchy) {
  const double a = 1.5;
  for (double s : {0.0, 0.5, 2.25, 3.0, 100.0, 1e6}) {
    double rho = robust_rho<sba::kSbaCauchyLog>(RobustLoss::kHuber, s, a);
    EXPECT_DOUBLE_EQ(rho, s <= a * a ? s : 2 * a * std::sqrt(s) - a * a) << s;
    rho = robust_rho<sba::kSbaCauchyLog>(RobustLoss::kCauchy, s, a);
    EXPECT_NEAR(rho, a * a * std::log(1 + s / (a * a)), 1e-15 * (1 + rho)) << s;
    // rho' against a central difference of rho (h = 1e-6 (1 + s): truncation ~h^2 rho''' , rounding
    // ~eps rho / h; 1e-6 relative covers both).
    for (RobustLoss k : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
      if (k == RobustLoss::kHuber && std::abs(s - a * a) < 1e-3) continue;  // the kink of rho''
      const double h = 1e-6 * (1 + s);
      const double rho1 = robust_weight(k, s, a);
      const double rp = robust_rho<sba::kSbaCauchyLog>(k, s + h, a);
      const double rm = robust_rho<sba::kSbaCauchyLog>(k, std::max(0.0, s - h), a);
      EXPECT_NEAR(rho1, (rp - rm) / (s + h - std::max(0.0, s - h)), 1e-6 * (1 + rho1)) << int(k) << " s " << s;
    }
  }
}

// The cost is summed in double whatever the kernels' precision (hls/sba/cost_sum.hpp). 2^20 float errors
// of a BAL problem's size (|eps| < 1 px): the float cost must equal the double sum of the float terms the
// kernel forms (s = e0 e0 + e1 e1 in float) to double rounding: each of the two sums (the kernel's on its
// lanes, the reference's left to right) is within 2^20 2^-53 = 1.2e-10 of the exact sum of its positive
// terms, so they differ by at most 2.4e-10 of it; the float accumulator on 4 lanes that the kernel had
// before misses by 2.3e-6 here.
TEST(RobustLoss, FloatErrorsAreSummedInDouble) {
  const int n = 1 << 20;
  std::vector<float> err(2 * n);
  unsigned state = 12345;
  for (float& e : err) {
    state = state * 1664525u + 1013904223u;
    e = float(state >> 8) / float(1 << 24) * 2.0f - 1.0f;
  }
  for (RobustLoss kind : {RobustLoss::kNone, RobustLoss::kCauchy}) {
    double want = 0;
    for (int o = 0; o < n; ++o)
      want += double(robust_rho<sba::kSbaCauchyLog>(kind, err[2 * o] * err[2 * o] + err[2 * o + 1] * err[2 * o + 1], 0.5f));
    want *= 0.5;
    sba::CostSum cost = 0;
    ASSERT_EQ((sba::robust_cost<float, 1 << 20>(n, err.data(), kind, 0.5f, &cost)), sba::SbaStatus::kOk);
    EXPECT_NEAR(cost, want, 2.4e-10 * want) << int(kind);
  }
}

// RMS distance of the camera centres C = -R^T t from the true ones after the best similarity (Umeyama):
// BA fixes the scene only up to a similarity (gauge), so raw parameter differences would measure the gauge.
double camera_error(const BalProblem& est, const BalProblem& truth) {
  const int m = est.num_cameras;
  Eigen::Matrix3Xd A(3, m), B(3, m);
  for (int j = 0; j < m; ++j)
    for (int which = 0; which < 2; ++which) {
      const double* c = which == 0 ? &est.cameras[9 * j] : &truth.cameras[9 * j];
      double a, b, cc, R[9];
      sba::rotation_coefficients(c, a, b, cc);
      sba::rotation_matrix(c, a, b, R);
      Eigen::Vector3d C;
      for (int r = 0; r < 3; ++r) C[r] = -(R[r] * c[3] + R[3 + r] * c[4] + R[6 + r] * c[5]);
      (which == 0 ? A : B).col(j) = C;
    }
  const Eigen::Matrix4d T = Eigen::umeyama(A, B, true);
  const Eigen::Matrix3Xd aligned = (T.topLeftCorner<3, 3>() * A).colwise() + T.topRightCorner<3, 1>();
  return std::sqrt((aligned - B).squaredNorm() / m);
}

// The outlier experiment. 16 cameras, 800 points seen by 4..7 cameras, 0.5 px noise; 5 % of the
// observations (at most one per point, only on points with >= 5 views, so the inlier-only problem keeps
// every point seen >= 4 times) get a gross error of 20..100 px per coordinate with random signs.
TEST(RobustLoss, OutliersAreRejectedToTheInlierOnlyAccuracy) {
  SyntheticOptions so;
  so.cameras = 16;
  so.points = 800;
  so.seed = 31;
  so.min_views = 4;
  so.max_views = 7;
  const SyntheticProblem s = make_synthetic(so);
  BalProblem dirty = s.initial, clean = s.initial;
  std::vector<int> views(s.initial.num_points, 0);
  for (int p : s.initial.obs_point) ++views[p];
  std::vector<char> hit(s.initial.num_points, 0), outlier(s.initial.num_observations, 0);
  unsigned state = 12345;
  auto uni = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24);
  };
  int outliers = 0;
  for (int o = 0; o < s.initial.num_observations; ++o) {
    const int p = s.initial.obs_point[o];
    if (views[p] < 5 || hit[p] || uni() > 0.09) continue;
    hit[p] = outlier[o] = 1;
    ++outliers;
    for (int c = 0; c < 2; ++c) dirty.observations[2 * o + c] += (uni() < 0.5 ? -1 : 1) * (20 + 80 * uni());
  }
  clean.obs_camera.clear();
  clean.obs_point.clear();
  clean.observations.clear();
  for (int o = 0; o < s.initial.num_observations; ++o) {
    if (outlier[o]) continue;
    clean.obs_camera.push_back(s.initial.obs_camera[o]);
    clean.obs_point.push_back(s.initial.obs_point[o]);
    clean.observations.push_back(s.initial.observations[2 * o]);
    clean.observations.push_back(s.initial.observations[2 * o + 1]);
  }
  clean.num_observations = static_cast<int>(clean.obs_camera.size());
  ASSERT_GT(outliers, s.initial.num_observations / 25);  // about 5 %
  BaOptions ls;
  ls.max_iterations = 100;
  const double e_inlier = camera_error(bundle_adjust(clean, ls).refined, s.truth);
  const double e_ls = camera_error(bundle_adjust(dirty, ls).refined, s.truth);
  // Tolerances. The inlier-only LS estimate is efficient for Gaussian noise; a robust estimate on the dirty
  // data loses (i) efficiency on the inliers, which it also downweights where |eps| > a: with a = 2 sigma
  // (a = 1 px, sigma = 0.5 px) about 0.95 for Huber and 0.82 for Cauchy (Huber 1981, ch. 4), i.e. camera
  // errors x 1.03 and x 1.10; and (ii) the outliers' remaining pull. Cauchy redescends: an outlier of
  // |eps| >= 28 px pulls with rho' |eps| = |eps| / (1 + |eps|^2 / a^2) <= 0.04 px, nothing against the
  // 0.5 px noise, so Cauchy's bound is 1.10 plus the scatter of a 16-camera error between two fits that
  // share their inlier noise: 1.3. Huber's pull stays a = 1 px per outlier (rho' |eps| = a): on ~6 % of the
  // observations that is up to sqrt(0.06) a / sigma = 0.49 E_inlier more error if the pulls add like noise
  // of rms a, so its bound is 1.03 + 0.49 plus the same scatter: 2. (Seeds 31..40 give 0.64..1.58 for
  // Huber and 0.96..1.21 for Cauchy; plain least squares 30..80.)
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    BaOptions rob = ls;
    rob.loss = loss;
    rob.loss_scale = 1.0;
    const BaResult r = bundle_adjust(dirty, rob);
    const double e_rob = camera_error(r.refined, s.truth);
    const double bound = loss == RobustLoss::kCauchy ? 1.3 : 2.0;
    EXPECT_LT(e_rob, bound * e_inlier) << "loss " << int(loss) << " inlier-only " << e_inlier << " LS " << e_ls;
    EXPECT_TRUE(std::string(status_name(r.status)).rfind("converged", 0) == 0) << status_name(r.status);
  }
  // Plain least squares on the same data is far off: the test can fail.
  EXPECT_GT(e_ls, 10 * e_inlier) << "inlier-only " << e_inlier;
}

}  // namespace
}  // namespace lmhls::ba
