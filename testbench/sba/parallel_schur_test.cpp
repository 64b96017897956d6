// The BA steps split between threads: the same bits for every thread count, and the same tiles, products
// and per-observation, per-camera and per-point blocks as the kernels (host/ba/parallel_schur.hpp and
// parallel_steps.hpp say why); the pool runs every task once and passes an exception on.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/matrix_free_product.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/y_blocks.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/parallel_schur.hpp"
#include "host/ba/parallel_steps.hpp"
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

// The matrix-free product in runs: the same bits for every thread count, and one matrix_free_product call
// to rounding (the camera sums are grouped by run: with entries of A and V*^-1 in [-1, 1] and of B in
// [-1e-2, 1e-2] every term A^T (B t) is below 1 and a camera sums about a hundred, so regrouping moves a sum
// by ~1e-14, far below 1e-9); the Schur-Jacobi blocks are the kernel's bit for bit, and A, B in point order
// are the kernel's.
// 2 x 10^4 observations give two point runs.
TEST(ParallelSchur, MatrixFreeProductHasTheSameBitsForEveryThreadCountAndIsTheKernels) {
  const Visibility v = build_visibility(problem(200, 5000, VisibilityKind::kCollection), TermLists::kCountOnly);
  ASSERT_GT(v.nnz, 20000);
  const std::size_t m = v.m, n = v.n, nnz = v.nnz;
  std::vector<double> ustar = blocks(81 * m, 6), vinv = blocks(9 * n, 7), a = blocks(18 * nnz, 8);
  std::vector<double> b = blocks(6 * nnz, 9);
  for (double& x : b) x *= 1e-2;  // D_j = U*_j - sum A^T B V*^-1 B^T A stays close to U*_j, made SPD below
  for (std::size_t j = 0; j < m; ++j)
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c)
        ustar[81 * j + 9 * r + c] = r == c ? 100.0 : 0.5 * (ustar[81 * j + 9 * r + c] + ustar[81 * j + 9 * c + r]);
  const std::vector<double> p = blocks(9 * m, 10);
  using Mx = HostMaxima;
  std::vector<int> point_cam(nnz);
  for (std::size_t k = 0; k < nnz; ++k) point_cam[k] = v.obs_camera[v.point_obs[k]];
  std::vector<double> abp_ref(sba::kJBlock * nnz), acc(9 * m), q_ref(9 * m), minv_ref(81 * m);
  sba::matrix_free_point_order<double, Mx::kObs>(v.nnz, v.point_obs.data(), a.data(), b.data(), abp_ref.data());
  sba::matrix_free_product<double, Mx::kCameras, Mx::kPoints, Mx::kObs>(v.m, v.n, v.point_ptr.data(),
                                                                        point_cam.data(), ustar.data(),
                                                                        abp_ref.data(), vinv.data(), p.data(),
                                                                        acc.data(), q_ref.data());
  ASSERT_EQ((sba::schur_jacobi_matrix_free<double, Mx::kCameras, Mx::kPoints, Mx::kObs>(
                v.m, v.cam_ptr.data(), v.obs_point.data(), ustar.data(), a.data(), b.data(), vinv.data(),
                minv_ref.data())),
            sba::SbaStatus::kOk);
  std::vector<double> first;
  for (const int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    ParallelMatrixFreeProduct<double> op(v, pool);
    EXPECT_EQ(op.runs(), 2);
    std::vector<double> abp(sba::kJBlock * nnz), minv(81 * m), q(9 * m, std::numeric_limits<double>::quiet_NaN());
    ParallelSteps<double>(v, pool).point_order(a.data(), b.data(), abp.data());
    EXPECT_EQ(abp, abp_ref) << "A and B in point order";
    ASSERT_TRUE(op.prepare(ustar.data(), a.data(), b.data(), vinv.data(), minv.data(), abp.data()));
    EXPECT_EQ(minv, minv_ref) << threads << " threads";
    op(p.data(), q.data());
    if (first.empty()) first = q;
    EXPECT_EQ(q, first) << threads << " threads";
    for (std::size_t i = 0; i < q.size(); ++i) ASSERT_NEAR(q[i], q_ref[i], 1e-9) << i;
  }
}

// Every step of ParallelSteps is the kernel over the whole problem, bit for bit, at 1, 2 and 3 threads.
// 2 x 10^4 observations give two runs of observations, cameras and points.
TEST(ParallelSteps, EveryStepIsTheKernelsBitForBitForEveryThreadCount) {
  const BalProblem b = problem(200, 5000, VisibilityKind::kCollection);
  const Visibility v = build_visibility(b, TermLists::kCountOnly);
  ASSERT_GT(v.nnz, 20000);
  const std::size_t m = v.m, n = v.n, nnz = v.nnz;
  using Mx = HostMaxima;
  const std::vector<double> cams(b.cameras), pts(b.points);
  const std::vector<double> err = blocks(2 * nnz, 11), w_in = blocks(27 * nnz, 12), vinv = blocks(9 * n, 13);
  const std::vector<double> ea = blocks(9 * m, 14), eb = blocks(3 * n, 15), da = blocks(9 * m, 16);
  struct Out {
    std::vector<double> A, B, U, V, W, eps_a, eps_b, Y, e, db;
    bool finite = false;
  };
  const auto sized = [&] {
    Out o;
    o.A.resize(18 * nnz);
    o.B.resize(6 * nnz);
    o.U.resize(81 * m);
    o.V.resize(9 * n);
    o.W.resize(27 * nnz);
    o.eps_a.resize(9 * m);
    o.eps_b.resize(3 * n);
    o.Y.resize(27 * nnz);
    o.e.resize(9 * m);
    o.db.resize(3 * n);
    return o;
  };
  Out ref = sized();
  ref.finite = sba::jacobian<double, Mx::kCameras, Mx::kPoints, Mx::kObs>(
                   v.m, v.n, v.cam_ptr.data(), v.obs_point.data(), cams.data(), pts.data(),
                   sba::JacobianMode::kAnalytic, ref.A.data(), ref.B.data()) == sba::SbaStatus::kOk;
  sba::compute_u<double, Mx::kCameras, Mx::kObs>(v.m, v.cam_ptr.data(), ref.A.data(), ref.U.data());
  sba::compute_v<double, Mx::kPoints, Mx::kObs>(v.n, v.point_ptr.data(), v.point_obs.data(), ref.B.data(),
                                                ref.V.data());
  sba::compute_w<double, Mx::kObs>(v.nnz, ref.A.data(), ref.B.data(), ref.W.data());
  sba::compute_eps_a<double, Mx::kCameras, Mx::kObs>(v.m, v.cam_ptr.data(), ref.A.data(), err.data(),
                                                     ref.eps_a.data());
  sba::compute_eps_b<double, Mx::kPoints, Mx::kObs>(v.n, v.point_ptr.data(), v.point_obs.data(), ref.B.data(),
                                                    err.data(), ref.eps_b.data());
  sba::y_blocks<double, Mx::kPoints, Mx::kObs>(v.nnz, v.obs_point.data(), w_in.data(), vinv.data(), ref.Y.data());
  sba::reduced_rhs<double, Mx::kCameras, Mx::kPoints, Mx::kObs>(v.m, v.cam_ptr.data(), v.obs_point.data(),
                                                                ea.data(), ref.Y.data(), eb.data(), ref.e.data());
  sba::back_substitution<double, Mx::kPoints, Mx::kCameras, Mx::kObs>(v.n, v.point_ptr.data(), v.point_obs.data(),
                                                                      v.obs_camera.data(), w_in.data(), vinv.data(),
                                                                      eb.data(), da.data(), ref.db.data());
  ASSERT_TRUE(ref.finite);
  for (const int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    const ParallelSteps<double> steps(v, pool);
    Out o = sized();
    o.finite = steps.jacobian(cams.data(), pts.data(), sba::JacobianMode::kAnalytic, o.A.data(), o.B.data());
    steps.camera_blocks(o.A.data(), o.B.data(), err.data(), o.U.data(), o.W.data(), o.eps_a.data());
    steps.point_blocks(o.B.data(), err.data(), o.V.data(), o.eps_b.data());
    steps.y_blocks(w_in.data(), vinv.data(), o.Y.data());
    steps.reduced_rhs(ea.data(), o.Y.data(), eb.data(), o.e.data());
    steps.back_substitution(w_in.data(), vinv.data(), eb.data(), da.data(), o.db.data());
    EXPECT_TRUE(o.finite);
    EXPECT_EQ(o.A, ref.A) << threads;
    EXPECT_EQ(o.B, ref.B) << threads;
    EXPECT_EQ(o.U, ref.U) << threads;
    EXPECT_EQ(o.V, ref.V) << threads;
    EXPECT_EQ(o.W, ref.W) << threads;
    EXPECT_EQ(o.eps_a, ref.eps_a) << threads;
    EXPECT_EQ(o.eps_b, ref.eps_b) << threads;
    EXPECT_EQ(o.Y, ref.Y) << threads;
    EXPECT_EQ(o.e, ref.e) << threads;
    EXPECT_EQ(o.db, ref.db) << threads;
  }
}

// Points numbered by their first camera (the adjuster's order): a permutation of the file's points, first
// cameras ascending (ties in file order), every observation still of its file point and camera, and S's
// pairs and term counts those of the file's numbering (S does not depend on how points are numbered).
TEST(ParallelSchur, PointsByFirstCameraArePermutedNotChanged) {
  const BalProblem b = problem(120, 3000, VisibilityKind::kCollection);
  const Visibility file = build_visibility(b), v = build_visibility(b, TermLists::kBuild, PointOrder::kByFirstCamera);
  EXPECT_TRUE(file.point_file.empty());
  ASSERT_EQ(v.point_file.size(), static_cast<std::size_t>(b.num_points));
  std::vector<int> seen(b.num_points, 0);
  for (int f : v.point_file) ++seen[f];
  EXPECT_EQ(seen, std::vector<int>(b.num_points, 1));
  for (int o = 0; o < v.nnz; ++o) {
    ASSERT_EQ(v.point_file[v.obs_point[o]], b.obs_point[v.file_obs[o]]);
    ASSERT_EQ(v.obs_camera[o], b.obs_camera[v.file_obs[o]]);
  }
  for (int i = 0; i + 1 < v.n; ++i) {
    const int a = v.point_cam[v.point_ptr[i]], c = v.point_cam[v.point_ptr[i + 1]];
    ASSERT_TRUE(a < c || (a == c && v.point_file[i] < v.point_file[i + 1])) << "points " << i << ", " << i + 1;
  }
  EXPECT_EQ(v.pair_cam, file.pair_cam);
  EXPECT_EQ(v.pair_ptr, file.pair_ptr);
  EXPECT_FALSE(std::is_sorted(v.point_file.begin(), v.point_file.end())) << "the file's order is already this one";
}

// Counting the terms without listing them gives the same pairs and counts.
TEST(ParallelSchur, CountOnlyVisibilityHasThePairsAndCountsWithoutTheLists) {
  const BalProblem b = problem(120, 3000, VisibilityKind::kCollection);
  const Visibility full = build_visibility(b), counted = build_visibility(b, TermLists::kCountOnly);
  EXPECT_EQ(counted.pair_cam, full.pair_cam);
  EXPECT_EQ(counted.pair_ptr, full.pair_ptr);
  EXPECT_EQ(counted.diag_pair, full.diag_pair);
  EXPECT_EQ(counted.num_terms(), static_cast<int>(full.term_y.size()));
  EXPECT_TRUE(counted.term_y.empty() && counted.term_w.empty());
}

// auto starts matrix-free (S never formed), unless the S tiles run on a shipped top (then pcg past the
// top's tile limit).
TEST(ParallelSchur, AutoPicksMatrixFreeBeyondTheTileLimitUnlessTheTilesRunOnATop) {
  const Visibility v = build_visibility(problem(800, 30000, VisibilityKind::kCollection), TermLists::kCountOnly);
  ASSERT_GT(v.num_pairs(), 20000);
  EXPECT_EQ(resolve_solver(SolverKind::kAuto, v), SolverKind::kMatrixFree);
  EXPECT_EQ(solver_reason(SolverKind::kAuto, v).rfind("auto: matrix-free: ", 0), 0u) << solver_reason(SolverKind::kAuto, v);
  EXPECT_EQ(resolve_solver(SolverKind::kAuto, v, true), SolverKind::kPcg);
  EXPECT_EQ(resolve_solver(SolverKind::kPcg, v), SolverKind::kPcg);
  EXPECT_FALSE(solver_uses_tiles(SolverKind::kMatrixFree));
  EXPECT_TRUE(solver_uses_tiles(SolverKind::kPcg));
}

// The matrix-free adjustment is the pcg one to rounding (the same S, solved by the same CG, its products
// summed in another order): the same steps accepted and, to 1e-9 relative, the same final cost (the stop
// tests act on 1e-3 forcing and 1e-6 function tolerances, far above the products' 1e-13 rounding); and the
// same bits for every thread count.
TEST(ParallelSchur, MatrixFreeAdjustmentIsThePcgOneToRoundingWithTheSameBitsForEveryThreadCount) {
  const BalProblem p = problem(150, 4000);
  const auto run = [&](SolverKind solver, int threads) {
    BaOptions o;
    o.solver = solver;
    o.max_iterations = 6;
    o.threads = threads;
    return bundle_adjust(p, o);
  };
  const BaResult pcg = run(SolverKind::kPcg, 1), one = run(SolverKind::kMatrixFree, 1),
                 three = run(SolverKind::kMatrixFree, 3);
  EXPECT_EQ(one.solver, "matrix-free");
  EXPECT_EQ(three.final_cost, one.final_cost);
  EXPECT_EQ(three.linear_iterations, one.linear_iterations);
  EXPECT_EQ(three.refined.cameras, one.refined.cameras);
  EXPECT_EQ(three.refined.points, one.refined.points);
  EXPECT_EQ(one.successful, pcg.successful);
  EXPECT_EQ(one.iterations, pcg.iterations);
  EXPECT_NEAR(one.final_cost, pcg.final_cost, 1e-9 * pcg.final_cost);
  EXPECT_LT(one.final_cost, 0.5 * one.initial_cost);
  EXPECT_EQ(one.terms, pcg.terms);  // counted for the model, though never listed
}

}  // namespace
}  // namespace lmhls::ba
