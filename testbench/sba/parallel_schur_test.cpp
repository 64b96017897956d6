// The BA steps split between threads: the same bits for every thread count, and the same tiles as the
// engine (host/ba/parallel_schur.hpp says why); the pool runs every task once and passes an exception on.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/parallel_schur.hpp"
#include "host/ba/sba_kernels.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {
namespace {

BalProblem problem(int cameras, int points, VisibilityKind kind = VisibilityKind::kBanded) {
  SyntheticOptions o;
  o.cameras = cameras;
  o.points = points;
  o.visibility = kind;
  o.max_views = 10;
  return make_synthetic(o).initial;
}

std::vector<double> blocks(std::size_t count, unsigned seed) {
  std::vector<double> out(count);
  unsigned x = seed * 2654435761u + 7;
  for (double& v : out) {
    x = x * 1664525u + 1013904223u;
    v = double(x >> 8) / double(1u << 24) * 2 - 1;
  }
  return out;
}

TEST(WorkerPool, RunsEveryTaskOnceAndPassesAnExceptionOn) {
  for (const int threads : {1, 2, 5}) {
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> hits(1000);
    for (int job = 0; job < 3; ++job) pool.run(1000, [&](int t) { ++hits[static_cast<std::size_t>(t)]; });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 3);
    EXPECT_THROW(pool.run(50, [](int t) { if (t == 17) throw std::runtime_error("task 17"); }), std::runtime_error);
    std::atomic<int> after{0};
    pool.run(10, [&](int) { ++after; });  // the pool still works after a failed job
    EXPECT_EQ(after.load(), 10);
  }
}

TEST(ParallelSchur, TilesAreTheEnginesBitForBit) {
  const Visibility v = build_visibility(problem(300, 9000));
  const std::vector<double> u = blocks(81 * static_cast<std::size_t>(v.m), 1);
  const std::vector<double> y = blocks(27 * static_cast<std::size_t>(v.nnz), 2), w = blocks(y.size(), 3);
  std::vector<double> serial(81 * static_cast<std::size_t>(v.num_pairs())), split(serial.size());
  using Mx = HostMaxima;
  ASSERT_EQ((sba::s_tile_engine<double, Mx::kCameras, Mx::kObs, Mx::kPairs, Mx::kTerms>(
                v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                u.data(), y.data(), w.data(), serial.data())),
            sba::SbaStatus::kOk);
  WorkerPool pool(3);
  ASSERT_TRUE(parallel_s_tiles<double>(v, pool, u.data(), y.data(), w.data(), split.data()));
  EXPECT_EQ(serial, split);
}

// The product: the same bits for 1, 2 and 4 threads; against one tile_product over all tiles it differs
// only by the grouping of the sums (one partial sum per run of tiles): each entry is a sum of at most
// 2 x 9 x (tiles touching the camera) products of values in [-1, 1), so the difference is below that
// count times the unit roundoff 1.1e-16 times a few; 1e-11 absolute covers it on this problem.
TEST(ParallelSchur, ProductHasTheSameBitsForEveryThreadCount) {
  const Visibility v = build_visibility(problem(400, 12000, VisibilityKind::kCollection));
  const std::vector<double> tiles = blocks(81 * static_cast<std::size_t>(v.num_pairs()), 4);
  const std::vector<double> p = blocks(9 * static_cast<std::size_t>(v.m), 5);
  std::vector<double> reference(p.size());
  using Mx = HostMaxima;
  sba::tile_product<double, Mx::kCameras, Mx::kPairs>(v.m, v.num_pairs(), v.pair_cam.data(), tiles.data(), p.data(),
                                                     reference.data());
  std::vector<double> first;
  for (const int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    ParallelTileProduct<double> op(v, pool);
    op.set_tiles(tiles.data());
    std::vector<double> q(p.size(), std::numeric_limits<double>::quiet_NaN());
    op(p.data(), q.data());
    if (first.empty()) first = q;
    EXPECT_EQ(q, first) << threads << " threads";
    for (std::size_t i = 0; i < q.size(); ++i) ASSERT_NEAR(q[i], reference[i], 1e-11) << i;
  }
}

TEST(ParallelSchur, AdjustmentHasTheSameBitsForEveryThreadCount) {
  const BalProblem p = problem(260, 6000);  // about 2600 tiles: two runs of the product (2048 tiles each)
  for (const SolverKind solver : {SolverKind::kPcg, SolverKind::kSparse}) {
    std::vector<BaResult> runs;
    for (const int threads : {1, 2, 3}) {
      BaOptions o;
      o.solver = solver;
      o.max_iterations = 8;
      o.threads = threads;
      runs.push_back(bundle_adjust(p, o));
      EXPECT_EQ(runs.back().threads, threads);
    }
    for (const BaResult& r : runs) {
      EXPECT_EQ(r.final_cost, runs[0].final_cost);
      EXPECT_EQ(r.iterations, runs[0].iterations);
      EXPECT_EQ(r.linear_iterations, runs[0].linear_iterations);
      EXPECT_EQ(r.refined.cameras, runs[0].refined.cameras);
      EXPECT_EQ(r.refined.points, runs[0].refined.points);
    }
    EXPECT_LT(runs[0].final_cost, 0.5 * runs[0].initial_cost);
  }
}

}  // namespace
}  // namespace lmhls::ba
