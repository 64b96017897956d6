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

// The reported objective is what the LM minimised: sum rho(f_i^2) in px^2 over the refined matches, recomputed
// here from the residuals by the definition of hls/common/robust_loss.hpp (independent of refine's code), at
// both ends. The LM accepts only steps that lower its cost; the kernel's cost is that of the normalised
// problem in its precision, so the host's double figure may differ from it by rounding; from the
// contaminated 8-point start (tens of pixels off) every loss must still fall strictly.
TEST(RobustLoss, ReportedObjectiveIsTheMinimisedOne) {
  lmhls::TwoViewSpec spec;
  spec.matches = 300;
  spec.seed = 5;
  spec.outlier_fraction = 0.2;
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
  for (auto loss : {lmhls::RobustLoss::kNone, lmhls::RobustLoss::kHuber, lmhls::RobustLoss::kCauchy}) {
    lmhls::RefineOptions o;
    o.loss = loss;
    o.loss_scale_px = 2.0;
    const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, F0, o);
    const auto objective = [&](const Eigen::Matrix3d& F) {
      double sum = 0;
      for (double f : lmhls::fundamental_residuals_px(F, tv.noisy, o.residual)) {
        const double s = f * f, c2 = o.loss_scale_px * o.loss_scale_px;
        sum += loss == lmhls::RobustLoss::kNone    ? s
               : loss == lmhls::RobustLoss::kHuber ? (s <= c2 ? s : 2 * o.loss_scale_px * std::sqrt(s) - c2)
                                                   : c2 * std::log(1 + s / c2);
      }
      return sum;
    };
    EXPECT_NEAR(r.objective_initial, objective(F0), 1e-9 * objective(F0)) << int(loss);
    EXPECT_NEAR(r.objective_final, objective(r.F), 1e-9 * objective(r.F)) << int(loss);
    EXPECT_LT(r.objective_final, r.objective_initial) << int(loss);
    EXPECT_EQ(r.objective_final, lmhls::refine_objective(r.F, tv.noisy, o));
  }
}
