// The LM bundle adjuster on synthetic problems with known truth: it reaches the noise floor.
//
// Noise floor: with Gaussian pixel noise sigma, the cost at the true parameters is 1/2 sigma^2 chi^2_N
// (N = 2 nnz residuals) and the cost at the least-squares optimum is 1/2 sigma^2 chi^2_(N-p), p = 9m + 3n - 7
// (the 7 gauge freedoms of a similarity do not change the cost). So final / truth ~ Beta((N-p)/2, p/2)
// with mean (N - p) / N and standard deviation sqrt(p (N - p) / (N^2 (N/2 + 1))). A converged adjuster
// must be at or below the truth's cost and within a few standard deviations of that mean.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

// PCG (inexact steps: model-decrease test eta = 0.1, residual 1e-3, by default) and CHOLMOD reach the noise
// floor dense reaches, on a banded and on a photo-collection problem. The PCG run may stop on the function
// tolerance (1e-6 relative change) slightly above the optimum: an inexact Newton step with forcing eta
// reduces the distance to the optimum by a factor ~eta per step, so when the change falls below 1e-6 the
// remaining gap is at most ~1e-6 / (1 - eta) of the cost; 1e-5 of slack covers that with margin.
TEST(BundleAdjuster, PcgAndCholmodReachTheDenseNoiseFloor) {
  SyntheticOptions co;
  co.visibility = VisibilityKind::kCollection;
  co.cameras = 60;
  co.points = 1500;
  co.seed = 21;
  const SyntheticProblem problems[] = {problem(12, 400, 4), make_synthetic(co)};
  for (const auto& s : problems) {
    BaOptions dense, sparse, pcg;
    dense.solver = SolverKind::kDense;
    sparse.solver = SolverKind::kSparse;
    pcg.solver = SolverKind::kPcg;
    const BaResult a = bundle_adjust(s.initial, dense), b = bundle_adjust(s.initial, sparse),
                   c = bundle_adjust(s.initial, pcg);
    expect_noise_floor(s, a);
    expect_noise_floor(s, b);
    expect_noise_floor(s, c, 1e-5);
    EXPECT_NEAR(b.final_cost, a.final_cost, 1e-9 * a.final_cost);
    EXPECT_NEAR(c.final_cost, a.final_cost, 1e-5 * a.final_cost);
    EXPECT_EQ(c.solver, "pcg");
    EXPECT_GT(c.linear_iterations, c.iterations);  // at least one CG iteration per step, usually several
    EXPECT_EQ(a.linear_iterations, 0);
    EXPECT_GT(c.peak_rss_mb, 1.0);
  }
}

// The modeled s_solve is the solve the run used: PCG at the run's CG iterations per step, else the dense
// Cholesky kernel; the total follows.
TEST(BundleAdjuster, ModeledSolveIsTheSolveTheRunUsed) {
  const auto s = problem(12, 400, 4);
  BaOptions dense, pcg;
  dense.solver = SolverKind::kDense;
  pcg.solver = SolverKind::kPcg;
  const BaResult a = bundle_adjust(s.initial, dense), c = bundle_adjust(s.initial, pcg);
  auto step = [](const BaResult& r, const std::string& name) {
    for (const StepModel& m : r.hw_model)
      if (m.step == name) return m.cycles;
    return -1L;
  };
  EXPECT_EQ(a.s_solve_model, "dense_cholesky");
  EXPECT_EQ(c.s_solve_model, "pcg");
  EXPECT_DOUBLE_EQ(c.cg_iterations_per_step, double(c.linear_iterations) / c.iterations);
  EXPECT_EQ(step(c, "s_solve"), c.pcg_model.solve_cycles(c.cg_iterations_per_step));
  EXPECT_NE(step(a, "s_solve"), step(c, "s_solve"));
  // Everything but the solve is the same model.
  EXPECT_EQ(step(c, "total") - step(c, "s_solve"), step(a, "total") - step(a, "s_solve"));
  EXPECT_EQ(c.kc705_total_cycles - step(c, "s_solve"), a.kc705_total_cycles - step(a, "s_solve"));
}

TEST(BundleAdjuster, PcgInFloatReachesTheFloorWithinFloatResolution) {
  const auto s = problem(12, 400, 5);
  BaOptions o;
  o.solver = SolverKind::kPcg;
  o.use_float = true;
  const BaResult r = bundle_adjust(s.initial, o);
  // Float kernels resolve the cost to ~1e-4 relative (see FloatKernelsReachNoiseFloorWithinFloatResolution).
  expect_noise_floor(s, r, 1e-4);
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
  const BaResult f = bundle_adjust(full.initial, o), b = bundle_adjust(banded.initial, o);
  EXPECT_EQ(f.solver, "dense");
  EXPECT_EQ(f.solver_reason.rfind("auto: dense:", 0), 0u) << f.solver_reason;
  EXPECT_EQ(b.solver, "sparse");
  EXPECT_EQ(b.solver_reason.rfind("auto: sparse:", 0), 0u) << b.solver_reason;
  o.solver = SolverKind::kDense;
  const BaResult d = bundle_adjust(banded.initial, o);
  EXPECT_EQ(d.solver, "dense");
  EXPECT_EQ(d.solver_reason, "requested");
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
