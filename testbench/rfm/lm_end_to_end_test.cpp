// LM end to end on synthetic two-view data (random non-planar scene, two cameras, known F, 0.5 px noise)
// at the seed's sizes 20, 96 and 573 matches, both architectures and both precisions.
//
// Acceptance, per the objective's own geometry:
// - the refined F fits the matches at least as well as the initial 8-point F;
// - its RMS is within 1% of (or below) an independent reference minimiser of the same objective;
// - float and double agree to 1% in RMS: float's relative rounding (6e-8) perturbs F by far less than
//   the noise does, so any larger gap is an algorithmic error;
// - seed and stream reach the same minimum: RMS within 0.5% and |F_seed - F_stream| small in the
//   sense of residuals (checked through the RMS and the F difference in canonical scale).
#include <gtest/gtest.h>

#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"
#include "testbench/common/alloc_counter.hpp"
#include "hls/rfm/rfm_kernel.hpp"
#include "testbench/rfm/reference_minimizer.hpp"

namespace {

using lmhls::Arch;
using lmhls::Precision;

struct Case {
  int matches;
  std::uint64_t seed;
};

class LmEndToEnd : public ::testing::TestWithParam<Case> {};

TEST_P(LmEndToEnd, ReachesReferenceMinimumInBothArchitecturesAndPrecisions) {
  lmhls::TwoViewSpec spec;
  spec.matches = GetParam().matches;
  spec.seed = GetParam().seed;
  spec.noise_px = 0.5;
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  ASSERT_EQ(static_cast<int>(tv.noisy.size()), spec.matches);
  const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
  const lmhls::test::ReferenceFit ref = lmhls::test::reference_minimize(tv.noisy, F0);
  const double rms0 = lmhls::rms(lmhls::fundamental_residuals_px(F0, tv.noisy));

  lmhls::RefineResult results[2][2];
  for (int a = 0; a < 2; ++a)
    for (int p = 0; p < 2; ++p) {
      lmhls::RefineOptions o;
      o.arch = a == 0 ? Arch::kSeed : Arch::kStream;
      o.precision = p == 0 ? Precision::kDouble : Precision::kFloat;
      const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, F0, o);
      results[a][p] = r;
      SCOPED_TRACE(r.arch + "/" + r.precision);
      EXPECT_EQ(r.status, "converged");
      EXPECT_LE(r.rms_final_px, rms0 * (1 + 1e-9));
      EXPECT_LE(r.rms_final_px, ref.rms_px * 1.01);
      EXPECT_EQ(r.iterations, r.case1 + r.case2);
      EXPECT_GE(r.case1, 1);
      std::printf("n=%d %s/%s: rms %.4f -> %.4f px (reference %.4f), iterations %d (case1 %d, case2 %d)\n",
                  spec.matches, r.arch.c_str(), r.precision.c_str(), rms0, r.rms_final_px, ref.rms_px, r.iterations,
                  r.case1, r.case2);
    }
  for (int a = 0; a < 2; ++a)
    EXPECT_NEAR(results[a][1].rms_final_px, results[a][0].rms_final_px, 0.01 * results[a][0].rms_final_px);
  for (int p = 0; p < 2; ++p)
    EXPECT_NEAR(results[0][p].rms_final_px, results[1][p].rms_final_px, 0.005 * results[1][p].rms_final_px);
  // Same F up to sign in canonical scale; double paths agree closely.
  const Eigen::Matrix3d d = results[0][0].F - results[1][0].F;
  EXPECT_LE(d.norm(), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(SeedSizes, LmEndToEnd, ::testing::Values(Case{20, 20}, Case{96, 96}, Case{573, 573}));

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
