// The synthetic BAL generator (host/ba/synthetic.hpp): deterministic, and the collection layout has the
// structure it promises (heavy-tailed tracks, uneven camera popularity, connected landmarks, S sparse with
// dense landmark blocks), every observation in front of its camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

#include "hls/sba/camera_model.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/errors.hpp"

namespace lmhls::ba {
namespace {

SyntheticOptions collection(int cameras, int points, std::uint64_t seed) {
  SyntheticOptions o;
  o.visibility = VisibilityKind::kCollection;
  o.cameras = cameras;
  o.points = points;
  o.seed = seed;
  return o;
}

// The same seed gives the same problem with every compiler. Pinned values of a small problem of each kind,
// computed once (gcc and clang agree bit for bit). This fails if a draw's order depends on the compiler:
// Vector3d(rng.uniform(), rng.uniform(), rng.uniform()) evaluates its arguments right to left with gcc and
// left to right with clang. That gave the sanitizer (clang) build other problems than the normal one, and
// two of its tests failed on problems the gcc build never saw. Relative 1e-12 leaves room for a libm that
// rounds sin/cos/pow differently in the last bit; a reordered draw moves these values by O(1).
TEST(Synthetic, SameProblemWithEveryCompiler) {
  struct Pin {
    VisibilityKind kind;
    int observations;
    double obs0_x, point0_z, sum_observations, sum_points;
  };
  const Pin pins[] = {
      {VisibilityKind::kBanded, 150, 60.898851889275377, 1.9134840843215555, 1452.2045705046958, 7.5383755432459232},
      {VisibilityKind::kCollection, 112, -16.699195357835659, 0.55268291310340079, 1015.3108758943796,
       703.71694686627256}};
  for (const Pin& pin : pins) {
    SyntheticOptions o;
    o.visibility = pin.kind;
    o.cameras = 6;
    o.points = 40;
    o.seed = 3;
    const SyntheticProblem s = make_synthetic(o);
    double sum_obs = 0, sum_pts = 0;
    for (double v : s.initial.observations) sum_obs += v;
    for (double v : s.truth.points) sum_pts += v;
    const auto near = [](double got, double want) { return std::abs(got - want) <= 1e-12 * std::abs(want); };
    ASSERT_EQ(s.initial.num_observations, pin.observations);
    EXPECT_PRED2(near, s.initial.observations[0], pin.obs0_x);
    EXPECT_PRED2(near, s.truth.points[2], pin.point0_z);
    EXPECT_PRED2(near, sum_obs, pin.sum_observations);
    EXPECT_PRED2(near, sum_pts, pin.sum_points);
  }
}

TEST(Synthetic, SameSeedSameFileOtherSeedOtherFile) {
  for (VisibilityKind kind : {VisibilityKind::kBanded, VisibilityKind::kCollection}) {
    SyntheticOptions o = collection(80, 2000, 5);
    o.visibility = kind;
    const SyntheticProblem a = make_synthetic(o), b = make_synthetic(o);
    EXPECT_EQ(format_bal(a.initial), format_bal(b.initial));
    EXPECT_EQ(format_bal(a.truth), format_bal(b.truth));
    o.seed = 6;
    EXPECT_NE(format_bal(make_synthetic(o).initial), format_bal(a.initial));
  }
}

int median(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Synthetic, CollectionHasHeavyTailsLinksAndFrontFacingObservations) {
  const SyntheticProblem s = make_synthetic(collection(400, 20000, 3));
  const BalProblem& p = s.truth;
  std::vector<int> track(p.num_points, 0), per_camera(p.num_cameras, 0);
  for (int o = 0; o < p.num_observations; ++o) {
    ++track[p.obs_point[o]];
    ++per_camera[p.obs_camera[o]];
    // In front of the camera (BAL: P_z < 0) and inside a plausible image.
    const double* c = &p.cameras[9 * p.obs_camera[o]];
    const double* X = &p.points[3 * p.obs_point[o]];
    sba::Projection<double> pr;
    double a, b, cc;
    sba::project(c, X, pr, a, b, cc);
    EXPECT_LT(pr.P[2], 0.0) << "observation " << o;
    EXPECT_LT(std::abs(p.observations[2 * o]), 1500.0);
    EXPECT_LT(std::abs(p.observations[2 * o + 1]), 1500.0);
  }
  EXPECT_GE(*std::min_element(track.begin(), track.end()), 2);
  EXPECT_GE(*std::min_element(per_camera.begin(), per_camera.end()), 1);
  // Heavy tails: tracks P(len > x) ~ (2/x)^1.5, so the longest of 20000 is far beyond the median (2..3);
  // Zipf landmarks and Pareto cameras make the busiest camera many times the median one.
  EXPECT_LE(median(track), 4);
  EXPECT_GE(*std::max_element(track.begin(), track.end()), 10 * median(track));
  EXPECT_GE(*std::max_element(per_camera.begin(), per_camera.end()), 5 * median(per_camera));
  // Connected (the linking cameras join the landmarks), and S sparse: few of the m(m+1)/2 tiles.
  const Visibility v = build_visibility(p);
  std::vector<std::vector<int>> adj(v.m);
  for (int q = 0; q < v.num_pairs(); ++q) {
    adj[v.pair_cam[2 * q]].push_back(v.pair_cam[2 * q + 1]);
    adj[v.pair_cam[2 * q + 1]].push_back(v.pair_cam[2 * q]);
  }
  std::vector<char> seen(v.m, 0);
  std::queue<int> bfs;
  bfs.push(0);
  seen[0] = 1;
  int reached = 1;
  while (!bfs.empty()) {
    const int j = bfs.front();
    bfs.pop();
    for (int k : adj[j])
      if (!seen[k]) seen[k] = 1, ++reached, bfs.push(k);
  }
  EXPECT_EQ(reached, v.m);
  EXPECT_LT(v.num_pairs(), 0.2 * 0.5 * v.m * (v.m + 1.0));
}

TEST(Synthetic, SizesAndBadOptions) {
  const SyntheticProblem big = make_synthetic(collection(10000, 10000, 1));
  EXPECT_EQ(big.initial.num_cameras, 10000);
  EXPECT_GE(big.initial.num_observations, 20000);
  EXPECT_THROW(make_synthetic(collection(4, 100, 1)), UserError);  // too few cameras for two landmarks
  EXPECT_THROW(make_synthetic(collection(100, 50, 1)), UserError);  // fewer points than cameras
}

}  // namespace
}  // namespace lmhls::ba
