// Every status path of the LM core and the RFM kernel, and the core on a classic test function.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <limits>

#include "hls/lm/lm_core.hpp"
#include "hls/rfm/rfm_kernel.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

// Rosenbrock as least squares: f = (10 (x1 - x0^2), 1 - x0), minimum 0 at (1, 1). `flat` zeroes the
// Jacobian (f independent of x) to force a singular system.
struct Rosenbrock {
  using Scalar = double;
  static constexpr int kParams = 2;
  static constexpr int kMaxResiduals = 2;
  static constexpr bool kFusedNormalEquations = false;
  static constexpr bool kPrecisionStop = false;  // the seed's stop test (stage8_stop.hpp)
  static constexpr int Lanes = 4;
  struct State {
    double x[2];
  };
  bool flat = false;
  int residual_count() const { return 2; }
  bool state_is_finite(const State& s) const { return lmhls::hls_isfinite(s.x[0]) && lmhls::hls_isfinite(s.x[1]); }
  double state_norm(const State& s) const { return std::sqrt(s.x[0] * s.x[0] + s.x[1] * s.x[1]); }
  double parameter(const State& s, int k) const { return s.x[k]; }
  void perturb(const State& s, int k, double d, State& out) const {
    out = s;
    out.x[k] += d;
  }
  void retract(const State& s, const double h[2], State& out) const {
    out.x[0] = s.x[0] + h[0];
    out.x[1] = s.x[1] + h[1];
  }
  void residuals(const State& s, double f[2]) const {
    f[0] = flat ? 1.0 : 10 * (s.x[1] - s.x[0] * s.x[0]);
    f[1] = flat ? 2.0 : 1 - s.x[0];
  }
};

TEST(LmCore, SolvesRosenbrockWithBothSolvers) {
  for (auto solver : {lmhls::LmSolver::kLdlt, lmhls::LmSolver::kRowReduction}) {
    Rosenbrock obj;
    Rosenbrock::State x{{-1.2, 1.0}};
    lmhls::LmSettings<double> s;
    s.solver = solver;
    const auto r = lmhls::lm_solve(obj, x, s);
    EXPECT_EQ(r.status, lmhls::LmStatus::kConverged);
    EXPECT_NEAR(x.x[0], 1.0, 1e-6);
    EXPECT_NEAR(x.x[1], 1.0, 1e-6);
    EXPECT_EQ(r.counters.iterations, r.counters.case1 + r.counters.case2);
    EXPECT_GT(r.counters.case2, 0);  // Rosenbrock's valley forces rejected steps
    EXPECT_LT(r.cost_final, 1e-12);
  }
}

TEST(LmCore, ReportsMaxIterations) {
  Rosenbrock obj;
  Rosenbrock::State x{{-1.2, 1.0}};
  lmhls::LmSettings<double> s;
  s.max_iterations = 3;
  const auto r = lmhls::lm_solve(obj, x, s);
  EXPECT_EQ(r.status, lmhls::LmStatus::kMaxIterations);
  EXPECT_EQ(r.counters.iterations, 3);
}

TEST(LmCore, ReportsSingular) {
  Rosenbrock obj;
  obj.flat = true;  // J = 0, so A = 0 and mu_0 = tau * max diag A = 0
  Rosenbrock::State x{{0.5, 0.5}};
  for (auto solver : {lmhls::LmSolver::kLdlt, lmhls::LmSolver::kRowReduction}) {
    lmhls::LmSettings<double> s;
    s.solver = solver;
    EXPECT_EQ(lmhls::lm_solve(obj, x, s).status, lmhls::LmStatus::kSingular);
  }
}

TEST(LmCore, ReportsNonFiniteStart) {
  Rosenbrock obj;
  Rosenbrock::State x{{std::numeric_limits<double>::quiet_NaN(), 1.0}};
  EXPECT_EQ(lmhls::lm_solve(obj, x, lmhls::LmSettings<double>{}).status, lmhls::LmStatus::kNonFiniteInput);
}

constexpr int kMax = 64;

struct KernelInput {
  double m[kMax][4];
  double F0[9];
  int n;
};

KernelInput make_input(int n) {
  lmhls::TwoViewSpec spec;
  spec.matches = n;
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  KernelInput in{};
  in.n = n;
  for (int i = 0; i < n; ++i) {
    in.m[i][0] = tv.noisy[i].x1 / 320 - 1;
    in.m[i][1] = tv.noisy[i].y1 / 240 - 1;
    in.m[i][2] = tv.noisy[i].x2 / 320 - 1;
    in.m[i][3] = tv.noisy[i].y2 / 240 - 1;
  }
  Eigen::Matrix3d T;
  T << 1.0 / 320, 0, -1, 0, 1.0 / 240, -1, 0, 0, 1;
  const Eigen::Matrix3d Fn = T.inverse().transpose() * tv.F_true * T.inverse();
  for (int k = 0; k < 9; ++k) in.F0[k] = Fn(k / 3, k % 3) + 1e-3 * ((k % 3) - 1);
  return in;
}

template <lmhls::RfmArch A>
lmhls::LmStatus run(const KernelInput& in, double F[9], int n_override = -1) {
  lmhls::RfmParams<double> p;
  return lmhls::rfm_lm_kernel<double, kMax, A>(in.m, n_override < 0 ? in.n : n_override, in.F0, p, F).lm.status;
}

template <lmhls::RfmArch A>
void check_status_paths() {
  double F[9];
  KernelInput in = make_input(40);
  EXPECT_EQ(run<A>(in, F), lmhls::LmStatus::kConverged);
  EXPECT_EQ(run<A>(in, F, 7), lmhls::LmStatus::kInvalidSize);
  EXPECT_EQ(run<A>(in, F, kMax + 1), lmhls::LmStatus::kInvalidSize);
  for (double v : F) EXPECT_EQ(v, 0.0);
  KernelInput bad = in;
  bad.m[3][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(run<A>(bad, F), lmhls::LmStatus::kNonFiniteInput);
  for (double v : F) EXPECT_EQ(v, 0.0);  // never a silently non-finite F
  bad = in;
  bad.F0[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(run<A>(bad, F), lmhls::LmStatus::kNonFiniteInput);
  for (double v : F) EXPECT_EQ(v, 0.0);
  bad = in;
  for (double& v : bad.F0) v = 0;
  EXPECT_EQ(run<A>(bad, F), lmhls::LmStatus::kNonFiniteInput);
  lmhls::RfmParams<double> p;
  p.lm.max_iterations = 1;
  EXPECT_EQ((lmhls::rfm_lm_kernel<double, kMax, A>(in.m, in.n, in.F0, p, F).lm.status),
            lmhls::LmStatus::kMaxIterations);
}

TEST(RfmKernel, StatusPathsSeed) { check_status_paths<lmhls::RfmArch::kSeed>(); }
TEST(RfmKernel, StatusPathsStream) { check_status_paths<lmhls::RfmArch::kStream>(); }

}  // namespace
