// One pass of Algorithm 1 through every hls/sba kernel on a small problem (shared by the kernel and PCG
// testbenches), at maxima just above the visibility problem of sba_test_problem.hpp.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "hls/sba/augment.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/projection_error.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/reduced_solver.hpp"
#include "host/ba/visibility.hpp"

namespace lmhls::sba::test {

// Maxima of the test instantiation: just above the visibility problem, so size checks are real.
constexpr int kMaxCam = 8, kMaxPts = 64, kMaxObs = 160, kMaxPairs = 36, kMaxTerms = 512;

// All kernel outputs of one pass of Algorithm 1 at damping mu, precision T.
template <class T>
struct Pass {
  std::vector<T> cams, pts, meas, pred, err, A, B, U, V, W, ea, eb, Us, Vs, Vi, Y, S, e, da, db;
  CostSum cost = 0;
  bool solved = false;
};

template <class T>
inline Pass<T> run_pass(const ba::BalProblem& p, const ba::Visibility& v, double mu, JacobianMode mode,
                 DampingMode damping = DampingMode::kDiagonal) {
  Pass<T> r;
  const int m = v.m, n = v.n, nnz = v.nnz;
  auto cvt = [](const std::vector<double>& x) { return std::vector<T>(x.begin(), x.end()); };
  r.cams = cvt(p.cameras);
  r.pts = cvt(p.points);
  r.meas.resize(2 * nnz);
  for (int o = 0; o < nnz; ++o)
    for (int c = 0; c < 2; ++c) r.meas[2 * o + c] = T(p.observations[2 * v.file_obs[o] + c]);
  r.pred.resize(2 * nnz);
  r.err.resize(2 * nnz);
  r.A.resize(18 * nnz);
  r.B.resize(6 * nnz);
  r.U.resize(81 * m);
  r.Us.resize(81 * m);
  r.V.resize(9 * n);
  r.Vs.resize(9 * n);
  r.Vi.resize(9 * n);
  r.W.resize(27 * nnz);
  r.Y.resize(27 * nnz);
  r.ea.resize(9 * m);
  r.e.resize(9 * m);
  r.da.resize(9 * m);
  r.eb.resize(3 * n);
  r.db.resize(3 * n);
  r.S.resize(81 * v.num_pairs());
  EXPECT_EQ((projection_error<T, kMaxCam, kMaxPts, kMaxObs>(m, n, v.cam_ptr.data(), v.obs_point.data(),
                                                             r.cams.data(), r.pts.data(), r.meas.data(),
                                                             r.pred.data(), r.err.data(), &r.cost)),
            SbaStatus::kOk);
  EXPECT_EQ((jacobian<T, kMaxCam, kMaxPts, kMaxObs>(m, n, v.cam_ptr.data(), v.obs_point.data(), r.cams.data(),
                                                    r.pts.data(), mode, r.A.data(), r.B.data())),
            SbaStatus::kOk);
  EXPECT_EQ((compute_u<T, kMaxCam, kMaxObs>(m, v.cam_ptr.data(), r.A.data(), r.U.data())), SbaStatus::kOk);
  EXPECT_EQ((compute_v<T, kMaxPts, kMaxObs>(n, v.point_ptr.data(), v.point_obs.data(), r.B.data(), r.V.data())),
            SbaStatus::kOk);
  EXPECT_EQ((compute_w<T, kMaxObs>(nnz, r.A.data(), r.B.data(), r.W.data())), SbaStatus::kOk);
  EXPECT_EQ((compute_eps_a<T, kMaxCam, kMaxObs>(m, v.cam_ptr.data(), r.A.data(), r.err.data(), r.ea.data())),
            SbaStatus::kOk);
  EXPECT_EQ((compute_eps_b<T, kMaxPts, kMaxObs>(n, v.point_ptr.data(), v.point_obs.data(), r.B.data(),
                                                r.err.data(), r.eb.data())),
            SbaStatus::kOk);
  EXPECT_EQ((augment_blocks<T, kMaxCam, 9>(m, r.U.data(), T(mu), damping, T(1e-6), T(1e30), r.Us.data())),
            SbaStatus::kOk);
  EXPECT_EQ((augment_blocks<T, kMaxPts, 3>(n, r.V.data(), T(mu), damping, T(1e-6), T(1e30), r.Vs.data())),
            SbaStatus::kOk);
  EXPECT_EQ((v_inverse<T, kMaxPts>(n, r.Vs.data(), r.Vi.data())), SbaStatus::kOk);
  EXPECT_EQ((y_blocks<T, kMaxPts, kMaxObs>(nnz, v.obs_point.data(), r.W.data(), r.Vi.data(), r.Y.data())),
            SbaStatus::kOk);
  EXPECT_EQ((s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, kMaxTerms>(
                m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                r.Us.data(), r.Y.data(), r.W.data(), r.S.data())),
            SbaStatus::kOk);
  EXPECT_EQ((reduced_rhs<T, kMaxCam, kMaxPts, kMaxObs>(m, v.cam_ptr.data(), v.obs_point.data(), r.ea.data(),
                                                       r.Y.data(), r.eb.data(), r.e.data())),
            SbaStatus::kOk);
  ba::ReducedSolver<T> solver(ba::SolverKind::kDense, v);
  r.solved = solver.solve(r.S.data(), r.e.data(), r.da.data());
  EXPECT_EQ((back_substitution<T, kMaxPts, kMaxCam, kMaxObs>(n, v.point_ptr.data(), v.point_obs.data(),
                                                             v.obs_camera.data(), r.W.data(), r.Vi.data(),
                                                             r.eb.data(), r.da.data(), r.db.data())),
            SbaStatus::kOk);
  return r;
}

}  // namespace lmhls::sba::test
