// The LM bundle adjuster on synthetic problems with known truth: it reaches the noise floor.
//
// Noise floor: with Gaussian pixel noise sigma, the cost at the true parameters is 1/2 sigma^2 chi^2_N
// (N = 2 nnz residuals) and the cost at the least-squares optimum is 1/2 sigma^2 chi^2_(N-p), p = 9m + 3n - 7
// (the 7 gauge freedoms of a similarity do not change the cost). So final / truth ~ Beta((N-p)/2, p/2)
// with mean (N - p) / N and standard deviation sqrt(p (N - p) / (N^2 (N/2 + 1))). A converged adjuster
// must be at or below the truth's cost and within a few standard deviations of that mean.
#include <gtest/gtest.h>

#include <cmath>

#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"

namespace lmhls::ba {
namespace {

struct Floor {
  double mean, sd;
};
Floor noise_floor(const BalProblem& p) {
  const double N = 2.0 * p.num_observations, q = 9.0 * p.num_cameras + 3.0 * p.num_points - 7.0;
  return {(N - q) / N, std::sqrt(q * (N - q) / (N * N * (N / 2 + 1)))};
}

SyntheticProblem problem(int cameras, int points, std::uint64_t seed, int min_views = 3, int max_views = 6) {
  SyntheticOptions o;
  o.cameras = cameras;
  o.points = points;
  o.seed = seed;
  o.min_views = min_views;
  o.max_views = max_views;
  return make_synthetic(o);
}

void expect_noise_floor(const SyntheticProblem& s, const BaResult& r, double slack = 0) {
  const double truth = bal_cost(s.truth);
  const Floor f = noise_floor(s.initial);
  EXPECT_TRUE(r.status.rfind("converged", 0) == 0) << r.status;
  EXPECT_LT(r.final_cost, r.initial_cost / 5);
  EXPECT_LE(r.final_cost, truth * (1 + 1e-9 + slack)) << "not at the optimum: above the cost of the truth";
  EXPECT_NEAR(r.final_cost / truth, f.mean, 5 * f.sd + slack) << "truth cost " << truth;
}

TEST(BundleAdjuster, DenseDoubleReachesNoiseFloor) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto s = problem(8, 300, seed);
    BaOptions o;
    const BaResult r = bundle_adjust(s.initial, o);
    expect_noise_floor(s, r);
    EXPECT_EQ(r.log.size(), static_cast<std::size_t>(r.iterations));
  }
}

TEST(BundleAdjuster, SparseSolverGivesTheSameResult) {
  const auto s = problem(12, 400, 4);
  BaOptions dense, sparse;
  dense.solver = SolverKind::kDense;
  sparse.solver = SolverKind::kSparse;
  const BaResult a = bundle_adjust(s.initial, dense), b = bundle_adjust(s.initial, sparse);
  expect_noise_floor(s, b);
  // Identical arithmetic up to the reduced solve (rounding ~ cond(S) eps per step), so the same path.
  EXPECT_NEAR(a.final_cost, b.final_cost, 1e-9 * a.final_cost);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(BundleAdjuster, TwoCamerasAndPointsSeenTwiceOnly) {
  const auto s = problem(2, 80, 5, 2, 2);
  BaOptions o;
  o.max_iterations = 100;
  expect_noise_floor(s, bundle_adjust(s.initial, o));
}

TEST(BundleAdjuster, FiniteDifferenceJacobianConverges) {
  const auto s = problem(6, 200, 6);
  BaOptions o;
  o.jacobian = sba::JacobianMode::kCentralDifference;
  expect_noise_floor(s, bundle_adjust(s.initial, o));
}

TEST(BundleAdjuster, FloatKernelsReachNoiseFloorWithinFloatResolution) {
  const auto s = problem(8, 300, 7);
  BaOptions o;
  o.use_float = true;
  const BaResult r = bundle_adjust(s.initial, o);
  // Residuals are differences of ~100 px coordinates evaluated in float (ulp ~1e-5 px at 100 px) against
  // 0.5 px noise: the reachable cost is within ~1e-4 relative of the double optimum.
  EXPECT_LT(r.final_cost, r.initial_cost / 5);
  const double truth = bal_cost(s.truth);
  const Floor f = noise_floor(s.initial);
  EXPECT_LE(r.final_cost, truth * (1 + 1e-4));
  EXPECT_NEAR(r.final_cost / truth, f.mean, 5 * f.sd + 1e-3);
}

TEST(BundleAdjuster, RejectedStepsShrinkTheRegionAndStillConverge) {
  // A far start (rotations ~0.5 rad per component, points ~0.5 off, initial cost ~2e4 x the floor): the
  // first trust-region steps overshoot (6 rejections with this seed), so the step control must reject and
  // shrink before it converges.
  SyntheticOptions so;
  so.cameras = 8;
  so.points = 300;
  so.seed = 12;
  so.perturb_rotation = 0.5;
  so.perturb_translation = 1.0;
  so.perturb_point = 0.5;
  so.perturb_focal = 0.1;
  const auto s = make_synthetic(so);
  BaOptions o;
  o.max_iterations = 200;
  const BaResult r = bundle_adjust(s.initial, o);
  int rejected = 0;
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    if (!r.log[k].accepted) {
      ++rejected;
      if (k + 1 < r.log.size()) {
        EXPECT_LT(r.log[k + 1].radius, r.log[k].radius);
      }
    }
  }
  EXPECT_GT(rejected, 0);
  expect_noise_floor(s, r);
}

TEST(BundleAdjuster, ZeroIterationsKeepsTheStart) {
  const auto s = problem(4, 60, 8);
  BaOptions o;
  o.max_iterations = 0;
  const BaResult r = bundle_adjust(s.initial, o);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.status, "max_iterations");
  EXPECT_EQ(r.refined.cameras, s.initial.cameras);
  EXPECT_NEAR(r.final_cost, bal_cost(s.initial), 1e-12 * r.final_cost);
}

TEST(BundleAdjuster, AutoSolverFollowsTheDensityOfS) {
  // A short arc: every camera pair shares points (S full) -> dense. A 60-camera ring with 2..4 views per
  // point: S is banded, about 4 % of its tiles nonzero -> sparse.
  const auto full = problem(4, 100, 10);
  const auto banded = problem(60, 600, 10, 2, 4);
  BaOptions o;
  o.max_iterations = 1;
  EXPECT_EQ(bundle_adjust(full.initial, o).solver, "dense");
  EXPECT_EQ(bundle_adjust(banded.initial, o).solver, "sparse");
  o.solver = SolverKind::kDense;
  EXPECT_EQ(bundle_adjust(banded.initial, o).solver, "dense");
}

TEST(BundleAdjuster, CycleModelCoversEveryStep) {
  const auto s = problem(8, 300, 9);
  const BaResult r = bundle_adjust(s.initial, BaOptions{});
  ASSERT_EQ(r.hw_model.size(), 12u);  // eleven kernels + total
  long sum = 0;
  for (std::size_t k = 0; k + 1 < r.hw_model.size(); ++k) {
    EXPECT_GT(r.hw_model[k].cycles, 0) << r.hw_model[k].step;
    sum += r.hw_model[k].cycles;
  }
  EXPECT_EQ(r.hw_model.back().cycles, sum);
  // The engine is fed one term per clock, so it cannot beat one cycle per term, and every tile pays its
  // 81-cell fold: utilisation strictly between 0 and 1.
  EXPECT_GE(r.s_engine_cycles, r.terms);
  EXPECT_GT(r.mac_utilisation, 0.0);
  EXPECT_LT(r.mac_utilisation, 1.0);
  EXPECT_EQ(r.s_useful_macs, 243L * r.terms);
}

}  // namespace
}  // namespace lmhls::ba
