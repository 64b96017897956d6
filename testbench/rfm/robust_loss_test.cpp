// Robust refinement (IRLS, hls/common/robust_loss.hpp) on matches with 20% gross outliers, starting from the
// contaminated 8-point F (tens of pixels off). Plain least squares stays far from the truth (checked, so
// the data really are contaminated); Huber and Cauchy at 2 px must bring the true correspondences to
// within 1 px of the refined epipolar lines (the noise is 0.5 px), and both architectures must find the
// same minimum. Also the Sampson residual: both architectures agree on its minimum.
#include <gtest/gtest.h>

#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

double truth_error(const lmhls::TwoView& tv, const Eigen::Matrix3d& F) {
  return lmhls::rms(lmhls::fundamental_residuals_px(F, tv.exact));
}

TEST(RobustLoss, HuberAndCauchyRejectOutliers) {
  for (std::uint64_t seed : {1, 2, 3}) {
    lmhls::TwoViewSpec spec;
    spec.matches = 300;
    spec.seed = seed;
    spec.outlier_fraction = 0.2;
    const lmhls::TwoView tv = lmhls::make_two_view(spec);
    const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
    lmhls::RefineOptions o;
    const double plain = truth_error(tv, lmhls::refine_fundamental(tv.noisy, F0, o).F);
    EXPECT_GT(plain, 5.0) << "seed " << seed << ": outliers should bias plain least squares";
    for (auto loss : {lmhls::RobustLoss::kHuber, lmhls::RobustLoss::kCauchy}) {
      o.loss = loss;
      o.loss_scale_px = 2.0;
      double errors[2];
      for (int a = 0; a < 2; ++a) {
        o.arch = a == 0 ? lmhls::RfmArch::kSeed : lmhls::RfmArch::kStream;
        const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, F0, o);
        EXPECT_EQ(r.status, "converged");
        errors[a] = truth_error(tv, r.F);
        EXPECT_LT(errors[a], 1.0) << "seed " << seed << " loss " << int(loss) << " arch " << a;
      }
      EXPECT_NEAR(errors[0], errors[1], 0.01 * errors[1] + 1e-6);
    }
  }
}

TEST(SampsonResidual, BothArchitecturesAgree) {
  lmhls::TwoViewSpec spec;
  spec.matches = 96;
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
  lmhls::RefineOptions o;
  o.residual = lmhls::RfmResidual::kSampson;
  o.arch = lmhls::RfmArch::kSeed;
  const lmhls::RefineResult seed = lmhls::refine_fundamental(tv.noisy, F0, o);
  o.arch = lmhls::RfmArch::kStream;
  const lmhls::RefineResult stream = lmhls::refine_fundamental(tv.noisy, F0, o);
  EXPECT_EQ(seed.status, "converged");
  EXPECT_EQ(stream.status, "converged");
  EXPECT_LE(stream.rms_final_px, stream.rms_initial_px);
  EXPECT_NEAR(seed.rms_final_px, stream.rms_final_px, 0.005 * stream.rms_final_px);
  EXPECT_LE((seed.F - stream.F).norm(), 1e-4);
}

}  // namespace
