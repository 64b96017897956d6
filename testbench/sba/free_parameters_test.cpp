// The adjuster over free parameters (host/ba/free_parameters.hpp): the reduced solve against P^T S P built
// densely by Eigen, and a bundle adjustment with shared and held intrinsics against finite differences of
// the cost (stationarity in the free parameters) and against its own invariants (copies stay equal, held
// values stay put).
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/reduced_solver.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/errors.hpp"

namespace lmhls::ba {
namespace {

// Cameras 0 and 1 share f and k1 (k2 held for both), camera 2 has its own f, k1, k2; camera 3 holds its
// whole pose (a fixed reference) and shares f with camera 2.
FreeParameters sharing_map(int cameras, int& count) {
  FreeParameters f;
  int next = 0;
  const int f01 = next++, k01 = next++, f23 = next++;
  for (int j = 0; j < cameras; ++j) {
    for (int p = 0; p < 6; ++p) f.index.push_back(j == 3 ? -1 : next++);
    if (j <= 1) {
      f.index.insert(f.index.end(), {f01, k01, -1});
    } else if (j == 2) {
      f.index.push_back(f23);
      f.index.push_back(next++);
      f.index.push_back(next++);
    } else {
      f.index.insert(f.index.end(), {f23, -1, -1});
    }
  }
  f.count = count = next;
  return f;
}

SyntheticProblem four_camera_problem(double noise_px) {
  SyntheticOptions o;
  o.cameras = 4;
  o.points = 120;
  o.noise_px = noise_px;
  o.min_views = 2;
  o.max_views = 4;
  o.seed = 21;
  return make_synthetic(o);
}

TEST(FreeParameters, ReducedSolveIsTheDenseSolveOfPTransposeSP) {
  // Random SPD per-image system of 4 cameras (every pair present, as the layout lists them), mapped by P:
  // the solver's d_theta must solve (P^T S P) d_theta = P^T e as Eigen's dense LLT does, and d_a = P d_theta.
  // Both factor a 30-dimensional SPD system of condition ~1e2 in double: agreement to 1e-10 relative.
  const SyntheticProblem sp = four_camera_problem(0.5);
  const Visibility vis = build_visibility(sp.initial);
  const int m = vis.m;
  ASSERT_EQ(m, 4);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(9 * m, 9 * m);
  for (int r = 0; r < A.rows(); ++r)
    for (int c = 0; c < A.cols(); ++c) A(r, c) = g(rng);
  const Eigen::MatrixXd S = A * A.transpose() + 9.0 * m * Eigen::MatrixXd::Identity(9 * m, 9 * m);
  std::vector<double> tiles(81 * vis.num_pairs());
  for (int p = 0; p < vis.num_pairs(); ++p) {
    const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c) tiles[81 * p + 9 * r + c] = S(9 * j + r, 9 * k + c);
  }
  // Only pairs the layout lists enter: zero the rest of S so the reference sees what the tiles say.
  Eigen::MatrixXd listed = Eigen::MatrixXd::Zero(9 * m, 9 * m);
  for (int p = 0; p < vis.num_pairs(); ++p) {
    const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
    listed.block<9, 9>(9 * j, 9 * k) = S.block<9, 9>(9 * j, 9 * k);
    listed.block<9, 9>(9 * k, 9 * j) = S.block<9, 9>(9 * k, 9 * j);
  }
  int count = 0;
  const FreeParameters free = sharing_map(m, count);
  ASSERT_EQ(free_parameters_violation(free, m), "");
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(9 * m, count);
  for (int r = 0; r < 9 * m; ++r)
    if (free.index[r] >= 0) P(r, free.index[r]) = 1;
  Eigen::VectorXd e(9 * m);
  for (int r = 0; r < e.size(); ++r) e[r] = g(rng);
  const Eigen::MatrixXd M = P.transpose() * listed * P;
  ASSERT_GT(M.llt().matrixL().toDenseMatrix().diagonal().minCoeff(), 0);
  const Eigen::VectorXd reference = M.llt().solve(P.transpose() * e);

  ReducedSolver<double> solver(SolverKind::kAuto, vis, PcgSettings(), nullptr, &free);
  std::vector<double> da(9 * m);
  ASSERT_TRUE(solver.solve(tiles.data(), e.data(), da.data()));
  const std::vector<double>& dt = solver.free_step();
  ASSERT_EQ(static_cast<int>(dt.size()), count);
  const double scale = reference.norm();
  for (int q = 0; q < count; ++q) EXPECT_NEAR(dt[q], reference[q], 1e-10 * scale) << q;
  for (int r = 0; r < 9 * m; ++r) EXPECT_EQ(da[r], free.index[r] >= 0 ? dt[free.index[r]] : 0.0) << r;
}

// 1/2 sum of squared BAL residuals with the free parameters theta written into every copy.
double cost_at(const BalProblem& base, const FreeParameters& free, const std::vector<double>& theta) {
  BalProblem p = base;
  for (std::size_t r = 0; r < free.index.size(); ++r)
    if (free.index[r] >= 0) p.cameras[r] = theta[free.index[r]];
  return bal_cost(p);
}

// The start of sharing_map's problem made consistent with the map: copies equal, held terms at 0 (the
// truth's distortion is small).
SyntheticProblem shared_start() {
  SyntheticProblem sp = four_camera_problem(0.5);
  std::vector<double>& cam = sp.initial.cameras;
  for (int p : {6, 7}) cam[9 + p] = cam[p];
  cam[8] = cam[9 + 8] = 0;
  cam[27 + 6] = cam[18 + 6];
  cam[27 + 7] = cam[27 + 8] = 0;
  return sp;
}

TEST(FreeParameters, BlocksGroupTheParametersCopiedByTheSameImages) {
  // sharing_map numbers f01 = 0, k01 = 1, f23 = 2, then the poses of images 0, 1, 2 (3..20) and image 2's
  // own k1, k2 (21, 22). Groups in the order of their first parameter: {f01, k01} (images 0 and 1), {f23}
  // (2 and 3), image 0's pose, image 1's pose, image 2's pose with its k1 and k2; image 3 owns nothing.
  int count = 0;
  const FreeParameters f = sharing_map(4, count);
  const FreeBlocks b = free_blocks(f, 4);
  ASSERT_EQ(b.blocks, 5);
  const std::vector<int> expect = {0, 1, 9, 18, 19, 20, 21, 22, 23, 27, 28, 29, 30, 31, 32,
                                   36, 37, 38, 39, 40, 41, 42, 43};
  EXPECT_EQ(b.slot, expect);
  int used = 0;
  for (char u : b.used) used += u;
  EXPECT_EQ(used, count);
  EXPECT_EQ(b.used.size(), 45u);
  EXPECT_EQ(b.shared, std::vector<char>({1, 1, 0, 0, 0}));
  // Every camera its own: one block per camera, its 9 in order (the layout of Schur-Jacobi).
  FreeParameters own;
  for (int q = 0; q < 27; ++q) own.index.push_back(q);
  own.count = 27;
  const FreeBlocks ob = free_blocks(own, 3);
  EXPECT_EQ(ob.blocks, 3);
  for (int q = 0; q < 27; ++q) EXPECT_EQ(ob.slot[q], q);
}

TEST(FreeParameters, MatrixFreeOverFreeParametersFollowsTheSparseSolve) {
  // The same adjustment with the reduced system over theta solved by CHOLMOD and by matrix-free PCG run to
  // a relative residual of 1e-12 (no model test): each step then agrees to about that residual times the
  // system's condition (~1e2 here), far below the LM's own tests, so the accepted steps are the same and
  // the costs agree to 1e-9 relative; copies and held values as in the sparse run, to the bit.
  const SyntheticProblem sp = shared_start();
  int count = 0;
  BaOptions o;
  o.free = sharing_map(4, count);
  o.max_iterations = 30;
  const BaResult sparse = bundle_adjust(sp.initial, o);
  o.solver = SolverKind::kMatrixFree;
  o.pcg.tolerance = 1e-12;
  o.pcg.model_tolerance = 0;
  const BaResult mf = bundle_adjust(sp.initial, o);
  EXPECT_EQ(sparse.solver, std::string("sparse"));
  EXPECT_EQ(mf.solver, std::string("matrix-free"));
  EXPECT_GT(mf.linear_iterations, 0);
  ASSERT_EQ(mf.log.size(), sparse.log.size());
  for (std::size_t k = 0; k < mf.log.size(); ++k) {
    EXPECT_EQ(mf.log[k].accepted, sparse.log[k].accepted) << k;
    EXPECT_NEAR(mf.log[k].cost, sparse.log[k].cost, 1e-9 * sparse.log[k].cost) << k;
  }
  EXPECT_LT(mf.final_cost, 0.5 * mf.initial_cost);
  const std::vector<double>& c = mf.refined.cameras;
  EXPECT_EQ(c[6], c[9 + 6]);
  EXPECT_EQ(c[7], c[9 + 7]);
  EXPECT_EQ(c[18 + 6], c[27 + 6]);
  for (int k : {8, 9 + 8, 27 + 7, 27 + 8}) EXPECT_EQ(c[k], sp.initial.cameras[k]) << k;
  for (int k = 27; k < 33; ++k) EXPECT_EQ(c[k], sp.initial.cameras[k]) << k;
}

TEST(FreeParameters, MatrixFreePreconditionerIsTheExactBlockOfASharedGroup) {
  // Every pose held, f and k1 shared by the four images, k2 held: P^T S P is 2 x 2, one shared group, so its
  // block-Jacobi block is the whole system, tiles between images included, and one preconditioned CG
  // iteration solves it (alpha = 1, x = S^-1 e, relative residual at rounding, far below 1e-10). A block
  // missing the cross-image terms (the sum of the images' own S_jj) needs a second iteration.
  SyntheticProblem sp = four_camera_problem(0.5);
  std::vector<double>& cam = sp.initial.cameras;
  FreeParameters f;
  for (int j = 0; j < 4; ++j) {
    for (int p = 0; p < 6; ++p) f.index.push_back(-1);
    f.index.insert(f.index.end(), {0, 1, -1});
    cam[9 * j + 6] = cam[6];
    cam[9 * j + 7] = cam[7];
    cam[9 * j + 8] = 0;
  }
  f.count = 2;
  BaOptions o;
  o.free = f;
  o.max_iterations = 5;
  o.solver = SolverKind::kMatrixFree;
  o.pcg.tolerance = 1e-10;
  o.pcg.model_tolerance = 0;
  const BaResult r = bundle_adjust(sp.initial, o);
  ASSERT_FALSE(r.log.empty());
  for (const IterationRecord& it : r.log) EXPECT_EQ(it.linear_iterations, 1) << "step " << it.iteration;
  EXPECT_LT(r.final_cost, r.initial_cost);
}

TEST(FreeParameters, SharedAndHeldIntrinsicsReachAStationaryPointOfTheFreeProblem) {
  SyntheticProblem sp = four_camera_problem(0.5);
  BalProblem& start = sp.initial;
  int count = 0;
  const FreeParameters free = sharing_map(start.num_cameras, count);
  // A start consistent with the map: copies equal, held terms at 0 (the truth's distortion is small).
  for (int p : {6, 7}) start.cameras[9 + p] = start.cameras[p];
  start.cameras[8] = start.cameras[9 + 8] = 0;
  start.cameras[27 + 6] = start.cameras[18 + 6];
  start.cameras[27 + 7] = start.cameras[27 + 8] = 0;
  BaOptions o;
  o.free = free;
  o.max_iterations = 200;
  o.function_tolerance = 1e-15;
  o.parameter_tolerance = 1e-15;
  o.gradient_tolerance = 1e-12;
  const BaResult r = bundle_adjust(start, o);
  ASSERT_NE(r.status, BaStatus::kNonFinite);
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_EQ(r.solver, std::string("sparse"));
  const std::vector<double>& c = r.refined.cameras;
  // Copies equal to the bit; held values unchanged (pose of camera 3, k2 of 0 and 1, k1 and k2 of 3).
  EXPECT_EQ(c[6], c[9 + 6]);
  EXPECT_EQ(c[7], c[9 + 7]);
  EXPECT_EQ(c[18 + 6], c[27 + 6]);
  for (int k : {8, 9 + 8, 27 + 7, 27 + 8}) EXPECT_EQ(c[k], start.cameras[k]) << k;
  for (int k = 27; k < 33; ++k) EXPECT_EQ(c[k], start.cameras[k]) << k;
  // Stationary in theta: central differences of the cost (not the adjuster's Jacobian) along each free
  // camera parameter, moving all its copies, against the same at the start. Step 1e-6 relative: the
  // truncation error (~h^2 f''') is ~1e-12 of the start gradient, far below the 1e-5 asked.
  std::vector<double> theta(count), theta0(count);
  for (std::size_t k = 0; k < free.index.size(); ++k)
    if (free.index[k] >= 0) {
      theta[free.index[k]] = c[k];
      theta0[free.index[k]] = start.cameras[k];
    }
  const auto gradient = [&](const BalProblem& base, std::vector<double> t) {
    std::vector<double> grad(count);
    for (int q = 0; q < count; ++q) {
      const double h = 1e-6 * std::max(1.0, std::abs(t[q])), x = t[q];
      t[q] = x + h;
      const double up = cost_at(base, free, t);
      t[q] = x - h;
      const double down = cost_at(base, free, t);
      t[q] = x;
      grad[q] = (up - down) / (2 * h);
    }
    return grad;
  };
  const std::vector<double> g_end = gradient(r.refined, theta), g_start = gradient(start, theta0);
  double end = 0, begin = 0;
  for (int q = 0; q < count; ++q) {
    end = std::max(end, std::abs(g_end[q]));
    begin = std::max(begin, std::abs(g_start[q]));
  }
  EXPECT_LT(end, 1e-5 * begin) << "start " << begin << ", end " << end;
}

TEST(FreeParameters, AMapThatDoesNotFitTheProblemIsRefused) {
  const SyntheticProblem sp = four_camera_problem(0.5);
  int count = 0;
  FreeParameters free = sharing_map(4, count);
  free.index.pop_back();
  BaOptions o;
  o.free = free;
  try {
    bundle_adjust(sp.initial, o);
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("35 parameter entries for 4 cameras"), std::string::npos) << e.what();
  }
  // One parameter at two places of a camera (a single focal length filling fx and fy) is a map, not an
  // error; a parameter that nothing copies any more is.
  free = sharing_map(4, count);
  free.index[0] = free.index[1];
  EXPECT_NE(free_parameters_violation(free, 4).find("free parameter 3 is copied by no camera"), std::string::npos)
      << free_parameters_violation(free, 4);
  free = sharing_map(4, count);
  ++free.count;
  EXPECT_NE(free_parameters_violation(free, 4).find("is copied by no camera"), std::string::npos);
}

}  // namespace
}  // namespace lmhls::ba
