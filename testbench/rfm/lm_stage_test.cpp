// Table-driven tests of stages 2, 3, 6 and 8 of the LM core against the formulas of the seed (Lee &
// Jeong 2014, Table 2) and of Madsen, Nielsen & Tingleff (2004, §3.2, eq. 3.2b), the seed's ref. [8].
// Each expected value is computed here from the printed formula, independently of the core's code, so a
// damping update that only costs iterations (nu not doubled, another floor, mu not reset) fails.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <limits>
#include <random>

#include "hls/lm/lm_core.hpp"
#include "hls/rfm/rfm_objective_stream.hpp"
#include "host/rfm/hartley_normalization.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

constexpr int P = 3;

// Stage 2: rho = (C - C_new) / (h^T (mu h - g)); -1 for a non-finite C_new or a predicted decrease <= 0.
TEST(LmStage2, GainRatioFollowsTheSeedFormula) {
  struct Row {
    double cost, cost_new, h[P], g[P], mu;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Row rows[] = {
      {10, 9, {0.1, -0.2, 0.3}, {-1, 2, -3}, 0.5},     // predicted 1.4 + 0.5 * 0.14 = 1.47
      {10, 11, {0.1, -0.2, 0.3}, {-1, 2, -3}, 0.5},    // cost went up: rho < 0
      {4, 1, {1, 0, 0}, {-2, 0, 0}, 0},                // Gauss-Newton exact quadratic: rho = 3 / 2
      {10, nan, {0.1, 0, 0}, {-1, 0, 0}, 1},           // non-finite trial
      {10, inf, {0.1, 0, 0}, {-1, 0, 0}, 1},
      {10, 9, {0, 0, 0}, {-1, 0, 0}, 1},               // h = 0: predicted 0
      {10, 9, {0.1, 0, 0}, {1, 0, 0}, 0},              // uphill h: predicted < 0
  };
  for (const Row& r : rows) {
    double predicted = 0;
    for (int k = 0; k < P; ++k) predicted += r.h[k] * (r.mu * r.h[k] - r.g[k]);
    const double expected = std::isfinite(r.cost_new) && predicted > 0 ? (r.cost - r.cost_new) / predicted : -1;
    EXPECT_DOUBLE_EQ((lmhls::predicted_decrease<double, P>(r.h, r.g, r.mu)), predicted);
    EXPECT_DOUBLE_EQ((lmhls::stage2_gain_ratio<double, P>(r.cost, r.cost_new, r.h, r.g, r.mu)), expected)
        << r.cost << " -> " << r.cost_new;
  }
}

// Stage 3: on acceptance x, f and the cost all become the trial's; the residuals beyond n are untouched.
struct TinyObjective {
  using Scalar = double;
  static constexpr int kMaxResiduals = 6;
  struct State {
    double x[2];
  };
  int n = 4;
  int residual_count() const { return n; }
};

TEST(LmStage3, AcceptCopiesStateResidualsAndCost) {
  const TinyObjective obj;
  TinyObjective::State x{{1, 2}}, x_new{{3, 4}};
  double f[6] = {1, 1, 1, 1, 7, 7}, f_new[6] = {2, 3, 4, 5, 6, 6};
  double cost = 10;
  lmhls::stage3_accept(obj, x, f, cost, x_new, f_new, 2.5);
  EXPECT_EQ(x.x[0], 3);
  EXPECT_EQ(x.x[1], 4);
  EXPECT_EQ(cost, 2.5);
  const double expected[6] = {2, 3, 4, 5, 7, 7};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f[i], expected[i]) << i;
}

// Stage 6, Nielsen's update: first mu = tau max diag A, nu = 2; accepted mu *= max(1/3, 1 - (2 rho - 1)^3),
// nu = 2; rejected mu *= nu, nu *= 2.
TEST(LmStage6, DampingFollowsNielsensUpdate) {
  const double A[P][P] = {{4, 1, 0}, {1, 9, 2}, {0, 2, 3}};
  double mu = -1, nu = -1;
  lmhls::stage6_damping<double, P>(true, true, 0.0, 1e-3, A, mu, nu);
  EXPECT_DOUBLE_EQ(mu, 9e-3);
  EXPECT_EQ(nu, 2);

  const double rhos[] = {1e-4, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0, 1.7};
  for (double rho : rhos) {
    double m = 2.0, n = 16;
    lmhls::stage6_damping<double, P>(false, true, rho, 1e-3, A, m, n);
    const double t = 2 * rho - 1;
    EXPECT_DOUBLE_EQ(m, 2.0 * std::max(1.0 / 3.0, 1 - t * t * t)) << rho;
    EXPECT_EQ(n, 2) << rho;
  }
  // A run of rejections: mu grows by 2, 4, 8, 16 (nu doubles each time), and one acceptance resets nu.
  double m = 1.0, n = 2.0;
  const double after[] = {2, 8, 64, 1024};
  for (double expected : after) {
    lmhls::stage6_damping<double, P>(false, false, -1.0, 1e-3, A, m, n);
    EXPECT_DOUBLE_EQ(m, expected);
  }
  EXPECT_EQ(n, 32);
  lmhls::stage6_damping<double, P>(false, true, 0.5, 1e-3, A, m, n);
  EXPECT_DOUBLE_EQ(m, 1024);
  EXPECT_EQ(n, 2);
}

// Stage 8, the seed's test ||h|| <= eps (||x|| + eps), on both sides of the threshold.
TEST(LmStage8, SeedStepTestAtItsThreshold) {
  const double eps = 1e-8, x_norm = 3;
  const double threshold = eps * (x_norm + eps);
  const double below[P] = {0.6 * threshold, 0.8 * threshold, 0};      // norm = threshold
  const double above[P] = {0.6 * threshold, 0.8 * threshold * 1.01, 0};
  EXPECT_TRUE((lmhls::stage8_small_step<double, P>(below, x_norm, eps)));
  EXPECT_FALSE((lmhls::stage8_small_step<double, P>(above, x_norm, eps)));
  const double zero[P] = {0, 0, 0};
  EXPECT_TRUE((lmhls::stage8_small_step<double, P>(zero, 0.0, eps)));
}

// Stage 8, the precision-aware test: each of its three parts, alone, on both sides.
TEST(LmStage8, PrecisionTestPartsAtTheirThresholds) {
  using lmhls::StopReason;
  const double g[P] = {-1, 0, 0};
  const double mu = 0;
  const double big_h[P] = {0.5, 0, 0};      // predicted decrease 0.5
  const double small_h[P] = {1e-3, 0, 0};   // predicted decrease 1e-3
  const double eps = 1e-8;
  bool undamped = false;
  // Cost change of the step just evaluated at / above the resolution.
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(big_h, g, mu, 1.0, eps, true, true, 0.01, 0.01, undamped)), StopReason::kCostChange);
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(big_h, g, mu, 1.0, eps, true, true, 0.0101, 0.01, undamped)), StopReason::kNone);
  // Iteration 0 has no cost change.
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(big_h, g, mu, 1.0, eps, false, true, 0.0, 0.01, undamped)), StopReason::kNone);
  // Predicted decrease of the next step.
  // (4/3) predicted <= delta_C: 1e-3 predicted stops at delta_C = 1.34e-3, not at 1.33e-3.
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(small_h, g, mu, 1.0, eps, true, true, 1.0, 1.34e-3, undamped)),
            StopReason::kPredictedDecrease);
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(small_h, g, mu, 1.0, eps, true, true, 1.0, 1.33e-3, undamped)),
            StopReason::kNone);
  // Step: eps_x = max(eps, 4 u). With a steep gradient the predicted decrease stays large.
  const double steep[P] = {-1e12, 0, 0};
  const double u = std::ldexp(1.0, -53);
  const double tiny_h[P] = {4 * u * (1 + 4 * u) * 0.999, 0, 0};
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(tiny_h, steep, mu, 1.0, 0.0, true, true, 1.0, 1e-9, undamped)), StopReason::kStep);
  const double larger_h[P] = {4 * u * (1 + 4 * u) * 1.01, 0, 0};
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(larger_h, steep, mu, 1.0, 0.0, true, true, 1.0, 1e-9, undamped)), StopReason::kNone);
  // The user's eps only ever widens the step test.
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(larger_h, steep, mu, 1.0, 1e-6, true, true, 1.0, 1e-9, undamped)), StopReason::kStep);
  // A predicted decrease at the resolution does not stop a damping-dominated step (3 mu |h|^2 > pred):
  // h = -g / (A + mu) with A = 1, mu = 99 predicts 0.0199, the undamped step h = 1 would predict 1.
  const double damped_h[P] = {0.01, 0, 0};
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(damped_h, g, 99.0, 1.0, eps, true, true, 1.0, 0.03, undamped)),
            StopReason::kNone);
  EXPECT_FALSE(undamped);
  // ... and an accepted step from a damped h is not trusted for the cost-change test; a rejected one is.
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(big_h, g, mu, 1.0, eps, true, false, 1e-4, 1e-3, undamped)),
            StopReason::kNone);
  EXPECT_TRUE(undamped);
  EXPECT_EQ((lmhls::stage8_precision_stop<double, P>(big_h, g, mu, 1.0, eps, true, true, 1e-4, 1e-3, undamped)),
            StopReason::kCostChange);
  // In float 4 u is 2.4e-7, above the seed's 1e-8.
  const float gf[P] = {-1e12f, 0, 0}, hf[P] = {2e-7f, 0, 0};
  EXPECT_EQ((lmhls::stage8_precision_stop<float, P>(hf, gf, 0.0f, 1.0f, 1e-8f, true, true, 1.0f, 1e-9f, undamped)),
            StopReason::kStep);
}

// delta_C of the stream objective, u (40 sqrt((w1 + w2) C) + 4 sqrt(n) C), and the claim in
// stage8_stop.hpp that it bounds float's rounding of the cost: float and double costs at the same
// (float-representable) point differ by less than delta_C / 5 on the synthetic sets, at the true F and
// at 50 random points around it.
TEST(LmStage8, CostResolutionBoundsFloatRounding) {
  constexpr int kMax = 2048;
  using ObjD = lmhls::RfmStreamObjective<double, kMax>;
  using ObjF = lmhls::RfmStreamObjective<float, kMax>;
  static ObjD od;
  static ObjF of;
  od.n = 100;
  od.set_weights(2, 7);
  const double u = std::ldexp(1.0, -53);
  EXPECT_DOUBLE_EQ(od.cost_resolution(50.0), u * (40 * std::sqrt(9.0 * 50) + 4 * 10.0 * 50));
  for (int n : {20, 96, 573, 2000}) {
    lmhls::TwoViewSpec spec;
    spec.matches = n;
    spec.seed = static_cast<std::uint64_t>(n);
    const lmhls::TwoView tv = lmhls::make_two_view(spec);
    const lmhls::Normalization norm = lmhls::hartley_normalize(tv.noisy);
    od.n = of.n = n;
    od.kind = of.kind = lmhls::RfmResidual::kSymmetric;
    od.set_weights(1 / (norm.scale1 * norm.scale1), 1 / (norm.scale2 * norm.scale2));
    of.set_weights(float(od.w1), float(od.w2));
    for (int i = 0; i < n; ++i) {
      const lmhls::Match& p = norm.normalized[static_cast<std::size_t>(i)];
      const float v[4] = {float(p.x1), float(p.y1), float(p.x2), float(p.y2)};
      of.m.set(i, v[0], v[1], v[2], v[3]);
      od.m.set(i, v[0], v[1], v[2], v[3]);
    }
    Eigen::Matrix3d Fn = lmhls::normalize_fundamental(tv.F_true, norm);
    Fn /= Fn.cwiseAbs().maxCoeff();
    float Ff[9];
    for (int k = 0; k < 9; ++k) Ff[k] = float(Fn(k / 3, k % 3));
    ObjF::State xf;
    of.init_state(Ff, xf);
    std::mt19937 rng(static_cast<unsigned>(n));
    std::normal_distribution<float> normal(0.0f, 1e-3f);
    double worst = 0;
    for (int trial = 0; trial <= 50; ++trial) {
      ObjF::State yf = xf;
      if (trial > 0) {
        float h[7];
        for (float& v : h) v = normal(rng);
        of.retract(xf, h, yf);
      }
      ObjD::State yd;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          yd.U[r][c] = yf.U[r][c];
          yd.V[r][c] = yf.V[r][c];
        }
      yd.s = yf.s;
      static double fd[kMax], Ad[7][7], gd[7];
      static float ff[kMax], Af[7][7], gf[7];
      const double cd = od.residuals_and_normal_equations(yd, fd, lmhls::RobustLoss::kNone, 1.0, Ad, gd);
      const float cf = of.residuals_and_normal_equations(yf, ff, lmhls::RobustLoss::kNone, 1.0f, Af, gf);
      const double resolution = static_cast<double>(of.cost_resolution(float(cd)));
      worst = std::max(worst, std::fabs(double(cf) - cd) / resolution);
    }
    std::printf("n=%d: max |C_float - C_double| / delta_C over 51 points = %.3f\n", n, worst);
    EXPECT_LE(worst, 0.2) << n;
  }
}

}  // namespace
