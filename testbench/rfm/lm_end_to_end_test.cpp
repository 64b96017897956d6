// LM end to end on synthetic two-view data (random non-planar scene, two cameras, known F, 0.5 px noise)
// at the seed's sizes 20, 96 and 573 matches (and 2000 for the stream architecture), both architectures,
// both precisions, both residuals, against an independent reference minimiser of the same objective
// (Eigen's MINPACK LM on another parametrisation, testbench/rfm/reference_minimizer.hpp).
//
// The checks are two-sided: a result far from the reference in EITHER direction fails, and the
// refinement has to close the gap between the 8-point start and the reference minimum.
//
// Tolerances (u = unit roundoff: 2^-53 double, 2^-24 float; F in canonical unit-Frobenius scale;
// C = n rms^2 the cost in pixels^2):
// - F. At a minimum the cost is flat to first order, so a minimiser that evaluates the cost with relative
//   rounding u locates F to O(sqrt(u)) times a conditioning factor (10 is ample for these problems):
//   ||F - F_ref|| <= 10 sqrt(u) = 1.5e-7 (double; ~1e-6 is what is asked) and 2.4e-3 (float), as in
//   the hand-off testbenches (testbench/handoff/rfm_handoff.hpp).
// - RMS. Float: the stream core stops when the predicted decrease is below the cost's resolution
//   delta_C = u (40 sqrt((w1 + w2) C) + 4 sqrt(n) C) (hls/lm/stage8_stop.hpp), so it ends within about
//   delta_C of the minimum, and the RMS within delta_C / (2 C) relative (8e-5 for 20 matches, 1.3e-5
//   for 573). The seed architecture keeps the seed's fixed-eps step test and forward differences of
//   relative step sqrt(u) (stage 4); in float that test ends on rounding noise after many rejected steps
//   (12 of 17 at 20 matches), so it is held only to 2 sqrt(u) = 4.9e-4 relative in the RMS.
//   Double: delta_C / (2 C) is ~1e-13, below the reference's own accuracy: MINPACK's forward-difference
//   Jacobian places its minimum to ~1e-8 in F, i.e. ~1e-12 relative in cost after conditioning, so
//   |rms - rms_ref| / rms_ref <= 1e-9.
// - Gap. (rms_0 - rms) / (rms_0 - rms_ref) >= 0.999 (double) / 0.95 (float): the start is 0.07-0.32%
//   above the minimum, so a core that barely moves fails even where the RMS bound is loose.
#include <gtest/gtest.h>

#include <cmath>

#include "host/rfm/hartley_normalization.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"
#include "testbench/common/alloc_counter.hpp"
#include "hls/rfm/rfm_kernel.hpp"
#include "testbench/rfm/reference_minimizer.hpp"

namespace {

using lmhls::RfmArch;
using lmhls::Precision;
using lmhls::RfmResidual;

struct Case {
  int matches;
  std::uint64_t seed;
  RfmResidual residual;
};

struct Tolerance {
  double f, rms, gap;
};

// cost_px2 = n rms_ref^2; w = 1/scale^2 of each image's Hartley normalisation.
Tolerance tolerance_of(RfmArch a, Precision p, int n, double cost_px2, double w1, double w2) {
  if (p == Precision::kDouble) return Tolerance{10 * std::sqrt(std::ldexp(1.0, -53)), 1e-9, 0.999};
  const double u = std::ldexp(1.0, -24);
  if (a == RfmArch::kSeed) return Tolerance{10 * std::sqrt(u), 2 * std::sqrt(u), 0.95};
  const double resolution = u * (40 * std::sqrt((w1 + w2) * cost_px2) + 4 * std::sqrt(double(n)) * cost_px2);
  return Tolerance{10 * std::sqrt(u), resolution / (2 * cost_px2), 0.95};
}

double sign_free_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

class LmEndToEnd : public ::testing::TestWithParam<Case> {};

TEST_P(LmEndToEnd, MatchesTheReferenceMinimumTightlyInBothArchitecturesAndPrecisions) {
  lmhls::TwoViewSpec spec;
  spec.matches = GetParam().matches;
  spec.seed = GetParam().seed;
  spec.noise_px = 0.5;
  const RfmResidual residual = GetParam().residual;
  const bool sampson = residual == RfmResidual::kSampson;
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  ASSERT_EQ(static_cast<int>(tv.noisy.size()), spec.matches);
  const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
  const lmhls::test::ReferenceFit ref = lmhls::test::reference_minimize(tv.noisy, F0, sampson);
  const Eigen::Matrix3d F_ref = lmhls::canonical_fundamental(ref.F);
  const double rms0 = lmhls::rms(lmhls::fundamental_residuals_px(F0, tv.noisy, residual));
  ASSERT_GT(rms0, ref.rms_px * (1 + 1e-5)) << "the start must be measurably above the minimum";
  const lmhls::Normalization norm = lmhls::hartley_normalize(tv.noisy);

  lmhls::RefineResult results[2][2];
  for (int a = 0; a < 2; ++a)
    for (int p = 0; p < 2; ++p) {
      lmhls::RefineOptions o;
      o.arch = a == 0 ? RfmArch::kSeed : RfmArch::kStream;
      o.precision = p == 0 ? Precision::kDouble : Precision::kFloat;
      o.residual = residual;
      if (spec.matches > 1000 && o.arch == RfmArch::kSeed) continue;  // the seed's J is slow at 2000
      const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, F0, o);
      results[a][p] = r;
      const Tolerance tol = tolerance_of(o.arch, o.precision, spec.matches, spec.matches * ref.rms_px * ref.rms_px,
                                         1 / (norm.scale1 * norm.scale1), 1 / (norm.scale2 * norm.scale2));
      SCOPED_TRACE(r.arch + "/" + r.precision + (sampson ? "/sampson" : "/symmetric"));
      const double f_err = sign_free_distance(r.F, F_ref);
      const double rms_err = std::fabs(r.rms_final_px - ref.rms_px) / ref.rms_px;
      const double gap = (rms0 - r.rms_final_px) / (rms0 - ref.rms_px);
      EXPECT_EQ(r.status, "converged");
      EXPECT_LE(f_err, tol.f);
      EXPECT_LE(rms_err, tol.rms);
      EXPECT_GE(gap, tol.gap);
      EXPECT_LE(gap, 1 + tol.rms * ref.rms_px / (rms0 - ref.rms_px));  // not far below the reference either
      EXPECT_EQ(r.iterations, r.case1 + r.case2);
      std::printf("n=%d %s/%s/%s: rms %.6f -> %.6f px (reference %.6f), |F-Fref| %.2e, rms rel %.2e (tol %.1e), gap %.6f, "
                  "iterations %d (case1 %d, case2 %d)\n",
                  spec.matches, r.arch.c_str(), r.precision.c_str(), sampson ? "sampson" : "symmetric", rms0,
                  r.rms_final_px, ref.rms_px, f_err, rms_err, tol.rms, gap, r.iterations, r.case1, r.case2);
    }
}

INSTANTIATE_TEST_SUITE_P(SeedSizes, LmEndToEnd,
                         ::testing::Values(Case{20, 20, RfmResidual::kSymmetric}, Case{96, 96, RfmResidual::kSymmetric},
                                           Case{573, 573, RfmResidual::kSymmetric},
                                           Case{2000, 2000, RfmResidual::kSymmetric},
                                           Case{20, 20, RfmResidual::kSampson}, Case{96, 96, RfmResidual::kSampson},
                                           Case{573, 573, RfmResidual::kSampson}));

TEST(LmHeap, KernelAllocatesNothing) {
  lmhls::TwoViewSpec spec;
  spec.matches = 96;
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  // Call the kernel directly, with its inputs prepared before counting starts.
  constexpr int kMax = 128;
  static double m[kMax][4];
  for (int i = 0; i < spec.matches; ++i) {
    m[i][0] = tv.noisy[i].x1 / 320 - 1;
    m[i][1] = tv.noisy[i].y1 / 240 - 1;
    m[i][2] = tv.noisy[i].x2 / 320 - 1;
    m[i][3] = tv.noisy[i].y2 / 240 - 1;
  }
  Eigen::Matrix3d T;
  T << 1.0 / 320, 0, -1, 0, 1.0 / 240, -1, 0, 0, 1;
  const Eigen::Matrix3d Fn = T.inverse().transpose() * lmhls::eight_point_fundamental(tv.noisy) * T.inverse();
  double F0[9], F[9];
  for (int k = 0; k < 9; ++k) F0[k] = Fn(k / 3, k % 3);
  lmhls::RfmParams<double> params;
  lmhls::RfmParams<float> paramsf;
  float mf[kMax][4], F0f[9], Ff[9];
  for (int i = 0; i < kMax; ++i)
    for (int c = 0; c < 4; ++c) mf[i][c] = float(m[i][c]);
  for (int k = 0; k < 9; ++k) F0f[k] = float(F0[k]);
  lmhls::test::AllocationScope scope;
  const auto r1 = lmhls::rfm_lm_kernel<double, kMax, lmhls::RfmArch::kSeed>(m, spec.matches, F0, params, F);
  const auto r2 = lmhls::rfm_lm_kernel<double, kMax, lmhls::RfmArch::kStream>(m, spec.matches, F0, params, F);
  const auto r3 = lmhls::rfm_lm_kernel<float, kMax, lmhls::RfmArch::kSeed>(mf, spec.matches, F0f, paramsf, Ff);
  const auto r4 = lmhls::rfm_lm_kernel<float, kMax, lmhls::RfmArch::kStream>(mf, spec.matches, F0f, paramsf, Ff);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(r1.lm.status, lmhls::LmStatus::kConverged);
  EXPECT_EQ(r2.lm.status, lmhls::LmStatus::kConverged);
  EXPECT_EQ(r3.lm.status, lmhls::LmStatus::kConverged);
  EXPECT_EQ(r4.lm.status, lmhls::LmStatus::kConverged);
}

}  // namespace
