// The PCG reduced solve (hls/sba/pcg_solve.hpp) against dense Eigen references, in float and double:
// Schur-Jacobi blocks = inverses of S's diagonal tiles, the tile product and the matrix-free product = the
// dense S p, CG converges to the dense solve, curvature and size failures are reported, nothing allocated.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

#include "hls/sba/pcg_cycle_model.hpp"
#include "hls/sba/matrix_free_product.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/pcg_solve_packed.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "sba_test_pass.hpp"
#include "sba_test_problem.hpp"
#include "testbench/common/alloc_counter.hpp"
#include "testbench/common/condition_number.hpp"

namespace lmhls::sba::test {
namespace {

constexpr int kMaxIt = 64;

template <class T>
class PcgSolve : public ::testing::Test {
 protected:
  void SetUp() override {
    problem = visibility_problem();
    vis = ba::build_visibility(problem);
    pass = run_pass<T>(problem, vis, 1e-2, JacobianMode::kAnalytic);
    const int nc = 9 * vis.m;
    S.setZero(nc, nc);
    for (int p = 0; p < vis.num_pairs(); ++p) {
      const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 9; ++c) {
          S(9 * j + r, 9 * k + c) = double(pass.S[81 * p + 9 * r + c]);
          S(9 * k + c, 9 * j + r) = double(pass.S[81 * p + 9 * r + c]);
        }
    }
    e.resize(nc);
    for (int i = 0; i < nc; ++i) e[i] = double(pass.e[i]);
  }
  static double eps() { return std::numeric_limits<T>::epsilon(); }
  // The camera of each point-ordered observation (pcg_solve_matrix_free's point_cam).
  std::vector<int> point_cameras() const {
    std::vector<int> c(vis.nnz);
    for (int k = 0; k < vis.nnz; ++k) c[k] = vis.obs_camera[vis.point_obs[k]];
    return c;
  }
  static double cond(const Eigen::MatrixXd& M) { return lmhls::test::condition_number(M); }
  ba::BalProblem problem;
  ba::Visibility vis;
  Pass<T> pass;
  Eigen::MatrixXd S;  // symmetric, from the engine's tiles (values rounded to T)
  Eigen::VectorXd e;
};

using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(PcgSolve, Scalars);

template <class T>
Eigen::VectorXd as_vector(const std::vector<T>& v) {
  Eigen::VectorXd x(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) x[i] = double(v[i]);
  return x;
}

TYPED_TEST(PcgSolve, PreconditionerIsTheInverseOfTheDiagonalTiles) {
  using T = TypeParam;
  const auto& v = this->vis;
  std::vector<T> Minv(81 * v.m);
  ASSERT_EQ((schur_jacobi_from_tiles<T, kMaxCam, kMaxPairs>(v.m, v.diag_pair.data(), this->pass.S.data(),
                                                             Minv.data())),
            SbaStatus::kOk);
  for (int j = 0; j < v.m; ++j) {
    const Eigen::MatrixXd D = this->S.block(9 * j, 9 * j, 9, 9);
    Eigen::MatrixXd Mi(9, 9);
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c) Mi(r, c) = double(Minv[81 * j + 9 * r + c]);
    // Cholesky inversion is backward stable: relative error <= c * cond(D) * eps, c ~ 9^2 for the
    // factorisation and the 9 pairs of triangular solves.
    const double bound = 100 * this->cond(D) * this->eps();
    EXPECT_LT((Mi - D.inverse()).norm() / D.inverse().norm(), bound) << "camera " << j;
    EXPECT_LT((Mi * D - Eigen::MatrixXd::Identity(9, 9)).norm(), bound) << "camera " << j;
  }
  // The matrix-free blocks (from U*, A, B and V*^-1, without tiles) are the same diagonal tiles.
  std::vector<T> Dk(81 * v.m);
  ASSERT_EQ((schur_diagonal_blocks<T, kMaxCam, kMaxPts, kMaxObs>(v.m, v.cam_ptr.data(), v.obs_point.data(),
                                                                 this->pass.Us.data(), this->pass.A.data(),
                                                                 this->pass.B.data(), this->pass.Vi.data(), Dk.data())),
            SbaStatus::kOk);
  for (int j = 0; j < v.m; ++j)
    for (int q = 0; q < 81; ++q)
      EXPECT_NEAR(double(Dk[81 * j + q]), double(this->pass.S[81 * v.diag_pair[j] + q]),
                  20 * this->eps() * this->S.block(9 * j, 9 * j, 9, 9).norm());
}

TYPED_TEST(PcgSolve, TileAndMatrixFreeProductsEqualTheDenseProduct) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  std::vector<T> p(nc), q_tile(nc), q_free(nc), abp(kJBlock * v.nnz), acc(nc);
  for (int i = 0; i < nc; ++i) p[i] = T(std::sin(1.0 + 3.7 * i));
  tile_product<T, kMaxCam, kMaxPairs>(v.m, v.num_pairs(), v.pair_cam.data(), r.S.data(), p.data(), q_tile.data());
  const std::vector<int> point_cam = this->point_cameras();
  matrix_free_point_order<T, kMaxObs>(v.nnz, v.point_obs.data(), r.A.data(), r.B.data(), abp.data());
  matrix_free_product<T, kMaxCam, kMaxPts, kMaxObs>(v.m, v.n, v.point_ptr.data(), point_cam.data(), r.Us.data(),
                                                    abp.data(), r.Vi.data(), p.data(), acc.data(), q_free.data());
  const Eigen::VectorXd pd = as_vector(p);
  const Eigen::VectorXd ref = this->S * pd;
  // Tile product: 9-term sums of the same T values, ~10 eps relative to |S| |p|.
  EXPECT_LT((as_vector(q_tile) - ref).norm() / (this->S.norm() * pd.norm()), 20 * this->eps());
  // Matrix-free: U* p - W (V*^-1 W^T p) cancels as S = U* - W V*^-1 W^T does in the engine, so the two
  // agree to rounding relative to |U*| |p| times the V* conditioning allowance of the S-tile test (1e4).
  Eigen::MatrixXd Ud = Eigen::MatrixXd::Zero(nc, nc);
  for (int j = 0; j < v.m; ++j)
    for (int q = 0; q < 81; ++q) Ud(9 * j + q / 9, 9 * j + q % 9) = double(r.Us[81 * j + q]);
  EXPECT_LT((as_vector(q_free) - ref).norm() / (Ud.norm() * pd.norm()),
            std::max(1e4 * this->eps(), 1e-11));
}

// The rotating lanes of the tile product's column sums and of schur_diagonal_blocks are the round-robin
// over fixed lanes they replaced, to the bit: row r of a tile (observation t of a camera) into lane r mod L
// (t mod L), the lanes folded in order by tree_reduce. The reference here is that schedule written out with
// indexed lanes; a fold from the wrong place rounds differently on these sums (terms of many magnitudes).
TYPED_TEST(PcgSolve, RotatingLanesAreTheRoundRobinBitForBit) {
  using T = TypeParam;
  constexpr int L = FpuStructure<Kintex7Fpu200<T>>::kAccumulatorLanes;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  std::vector<T> p(nc), q(nc), ref(nc, T(0));
  for (int i = 0; i < nc; ++i) p[i] = T(std::ldexp(1.0 + 0.3 * std::sin(1.7 * i), (i * 7) % 23 - 11));
  tile_product<T, kMaxCam, kMaxPairs>(v.m, v.num_pairs(), v.pair_cam.data(), r.S.data(), p.data(), q.data());
  for (int t = 0; t < v.num_pairs(); ++t) {
    const int j = v.pair_cam[2 * t], k = v.pair_cam[2 * t + 1];
    const T* s = r.S.data() + 81 * t;
    T lanes[L][9] = {};
    for (int row = 0; row < 9; ++row) {
      for (int c = 0; c < 9; ++c) lanes[row % L][c] = lanes[row % L][c] + s[9 * row + c] * p[9 * j + row];
      ref[9 * j + row] += tile_row_sum<T>(s, row, &p[9 * k]);
    }
    if (j == k) continue;
    for (int c = 0; c < 9; ++c) {
      T w[L];
      for (int l = 0; l < L; ++l) w[l] = lanes[l][c];
      ref[9 * k + c] += tree_reduce<T, L>(w);
    }
  }
  for (int i = 0; i < nc; ++i) EXPECT_EQ(q[i], ref[i]) << "tile product, entry " << i;

  std::vector<T> D(81 * v.m);
  ASSERT_EQ((schur_diagonal_blocks<T, kMaxCam, kMaxPts, kMaxObs>(v.m, v.cam_ptr.data(), v.obs_point.data(),
                                                                 r.Us.data(), r.A.data(), r.B.data(), r.Vi.data(),
                                                                 D.data())),
            SbaStatus::kOk);
  for (int j = 0; j < v.m; ++j) {
    T lanes[L][45] = {};
    for (int o = v.cam_ptr[j]; o < v.cam_ptr[j + 1]; ++o) {
      T term[45];
      schur_upper_term<T, 9>(r.A.data() + kABlock * o, r.B.data() + kBBlock * o,
                             r.Vi.data() + kVBlock * v.obs_point[o], term);
      const int l = (o - v.cam_ptr[j]) % L;
      for (int e = 0; e < 45; ++e) lanes[l][e] = lanes[l][e] + term[e];
    }
    T upper[45], sum[81];
    for (int e = 0; e < 45; ++e) {
      T w[L];
      for (int l = 0; l < L; ++l) w[l] = lanes[l][e];
      upper[e] = tree_reduce<T, L>(w);
    }
    unpack_upper<T, 9>(upper, sum);
    for (int q2 = 0; q2 < 81; ++q2) EXPECT_EQ(D[81 * j + q2], r.Us[81 * j + q2] - sum[q2]) << "camera " << j << " entry " << q2;
  }
}

// The matrix-free solve's e and back substitution read A and B where the tile path reads Y and W: the
// same sums regrouped (Y eps_b = A^T (B (V*^-1 eps_b)), W^T delta_a = B^T (A delta_a)), so they agree to
// rounding: a few eps relative to the sizes of the terms summed (|Y| |eps_b|, |W| |delta_a|), with the
// V* conditioning allowance of the product test for the V*^-1 folded into Y (1e4).
TYPED_TEST(PcgSolve, MatrixFreeRhsAndBackSubstitutionAreTheYAndWFormsToRounding) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const double tol = std::max(1e4 * this->eps(), 1e-11);
  std::vector<T> e(9 * v.m), t(3 * v.n);
  apply_v_inverse<T, kMaxPts>(v.n, r.Vi.data(), r.eb.data(), t.data());
  ASSERT_EQ((reduced_rhs_jacobian<T, kMaxCam, kMaxPts, kMaxObs>(v.m, v.cam_ptr.data(), v.obs_point.data(),
                                                                r.ea.data(), r.A.data(), r.B.data(), t.data(),
                                                                e.data())),
            SbaStatus::kOk);
  const double e_scale = as_vector(r.ea).norm() + as_vector(r.Y).norm() * as_vector(r.eb).norm();
  EXPECT_LT((as_vector(e) - as_vector(r.e)).norm() / e_scale, tol);
  EXPECT_GT((as_vector(r.e) - as_vector(r.ea)).norm(), 1e-2 * e_scale);  // the sum compared is not negligible
  std::vector<T> db(3 * v.n);
  ASSERT_EQ((back_substitution_jacobian<T, kMaxPts, kMaxCam, kMaxObs>(v.n, v.point_ptr.data(), v.point_obs.data(),
                                                                      v.obs_camera.data(), r.A.data(), r.B.data(),
                                                                      r.Vi.data(), r.eb.data(), r.da.data(),
                                                                      db.data())),
            SbaStatus::kOk);
  const double db_scale = as_vector(r.db).norm() + as_vector(r.Vi).norm() * (as_vector(r.eb).norm() +
                                                                           as_vector(r.W).norm() * as_vector(r.da).norm());
  EXPECT_LT((as_vector(db) - as_vector(r.db)).norm() / db_scale, tol);
  // From A and B in point order (what the matrix-free solve streams): the same terms in the same order.
  std::vector<T> abp(kJBlock * v.nnz), db_points(3 * v.n);
  matrix_free_point_order<T, kMaxObs>(v.nnz, v.point_obs.data(), r.A.data(), r.B.data(), abp.data());
  ASSERT_EQ((back_substitution_point_order<T, kMaxPts, kMaxCam, kMaxObs>(v.n, v.point_ptr.data(),
                                                                         v.point_cam.data(), abp.data(), r.Vi.data(),
                                                                         r.eb.data(), r.da.data(), db_points.data())),
            SbaStatus::kOk);
  EXPECT_EQ(db_points, db);
}

TYPED_TEST(PcgSolve, ConvergesToTheDenseSolveInBothForms) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  const Eigen::VectorXd x_ref = this->S.llt().solve(this->e);
  const double kappa = this->cond(this->S);
  // Forcing tolerance a few hundred eps above T's resolution so the recurrence can reach it.
  const T tolerance = T(sizeof(T) == sizeof(float) ? 1e-4 : 1e-11);
  for (int form = 0; form < 2; ++form) {
    std::vector<T> x(nc), Minv(81 * v.m), work(3 * nc), abp(kJBlock * v.nnz), acc(nc);
    const std::vector<int> point_cam = this->point_cameras();
    PcgReport<T> rep{};
    const SbaStatus st =
        form == 0 ? pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(v.m, v.num_pairs(), v.pair_cam.data(),
                                                             v.diag_pair.data(), r.S.data(), r.e.data(), tolerance,
                                                             kMaxIt, x.data(), Minv.data(), work.data(), &rep)
                  : pcg_solve_matrix_free<T, kMaxCam, kMaxPts, kMaxObs, kMaxIt>(
                        v.m, v.n, v.cam_ptr.data(), v.obs_point.data(), v.point_ptr.data(), v.point_obs.data(),
                        point_cam.data(), r.Us.data(), r.A.data(), r.B.data(), r.Vi.data(), r.e.data(), tolerance,
                        kMaxIt, x.data(), Minv.data(), work.data(), abp.data(), acc.data(), &rep);
    ASSERT_EQ(st, SbaStatus::kOk) << "form " << form;
    EXPECT_TRUE(rep.converged) << "form " << form << " residual " << rep.relative_residual;
    EXPECT_LE(double(rep.relative_residual), double(tolerance));
    EXPECT_GT(rep.iterations, 1);
    EXPECT_LE(rep.iterations, kMaxIt);
    // |x - x*| / |x*| <= cond(S) |e - S x| / |e|; the true residual is the recurrence's (<= tolerance) plus
    // the rounding gap of finite-precision CG, ~ iterations * eps relative (Greenbaum 1997, Thm 7.3.1).
    const Eigen::VectorXd xd = as_vector(x);
    const double bound = kappa * (double(tolerance) + 4.0 * rep.iterations * this->eps()) + 1e-12;
    EXPECT_LT((xd - x_ref).norm() / x_ref.norm(), bound) << "form " << form << " cond " << kappa;
    EXPECT_LT((this->e - this->S * xd).norm() / this->e.norm(),
              double(tolerance) + 10.0 * rep.iterations * this->eps() * kappa)
        << "form " << form;
  }
}

TYPED_TEST(PcgSolve, IterationLimitZeroRightHandSideAndSizes) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  std::vector<T> x(nc, T(7)), Minv(81 * v.m), work(3 * nc);
  PcgReport<T> rep{};
  ASSERT_EQ((pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(v.m, v.num_pairs(), v.pair_cam.data(), v.diag_pair.data(),
                                                       r.S.data(), r.e.data(), T(1e-12), 2, x.data(), Minv.data(),
                                                       work.data(), &rep)),
            SbaStatus::kOk);
  EXPECT_EQ(rep.iterations, 2);
  EXPECT_FALSE(rep.converged);
  EXPECT_GT(double(rep.relative_residual), 1e-12);
  EXPECT_LT(double(rep.relative_residual), 1.0);  // CG's A-norm error decreases; here the residual does too

  std::vector<T> zero(nc, T(0));
  ASSERT_EQ((pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(v.m, v.num_pairs(), v.pair_cam.data(), v.diag_pair.data(),
                                                       r.S.data(), zero.data(), T(1e-6), kMaxIt, x.data(),
                                                       Minv.data(), work.data(), &rep)),
            SbaStatus::kOk);
  EXPECT_EQ(rep.iterations, 0);
  for (T xi : x) EXPECT_EQ(xi, T(0));

  EXPECT_EQ((pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(v.m, v.num_pairs(), v.pair_cam.data(), v.diag_pair.data(),
                                                       r.S.data(), r.e.data(), T(1e-6), kMaxIt + 1, x.data(),
                                                       Minv.data(), work.data(), &rep)),
            SbaStatus::kTooLarge);
  EXPECT_EQ((pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(kMaxCam + 1, v.num_pairs(), v.pair_cam.data(),
                                                       v.diag_pair.data(), r.S.data(), r.e.data(), T(1e-6), kMaxIt,
                                                       x.data(), Minv.data(), work.data(), &rep)),
            SbaStatus::kTooLarge);
}

// Every kPcgResidualResetPeriod iterations r is recomputed as e - S x: one product more than the CG
// iterations (counted through the operator), and the residual reported at such an iteration is the true
// residual of the iterate returned, to the rounding of that product: |e - S x| computed in T differs from
// the exact one by <= ~9 eps |S| |x| per row (9-term tile sums, twice for the fold) plus eps |e|.
TYPED_TEST(PcgSolve, ResidualIsRecomputedFromTheIterateEveryTenIterations) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  struct CountingProduct {
    TileOperator<T, kMaxCam, kMaxPairs> tiles;
    int* calls;
    void operator()(const T* p, T* q) const {
      ++*calls;
      tiles(p, q);
    }
  };
  std::vector<T> Minv(81 * v.m);
  ASSERT_EQ((schur_jacobi_from_tiles<T, kMaxCam, kMaxPairs>(v.m, v.diag_pair.data(), r.S.data(), Minv.data())),
            SbaStatus::kOk);
  for (int limit : {9, 10, 20}) {
    int calls = 0;
    const CountingProduct op = {{v.m, v.num_pairs(), v.pair_cam.data(), r.S.data()}, &calls};
    std::vector<T> x(nc), work(3 * nc);
    PcgReport<T> rep{};
    ASSERT_EQ((pcg_iterate<T, 9 * kMaxCam, kMaxIt>(nc, op, Minv.data(), r.e.data(), T(0), limit, x.data(),
                                                   work.data(), &rep)),
              SbaStatus::kOk);
    ASSERT_EQ(rep.iterations, limit) << "the problem converges before " << limit << " iterations";
    EXPECT_EQ(calls, pcg_products(limit));
    EXPECT_EQ(calls, limit + limit / 10);
    if (limit % kPcgResidualResetPeriod != 0) continue;
    const Eigen::VectorXd xd = as_vector(x);
    const double true_residual = (this->e - this->S * xd).norm() / this->e.norm();
    const double rounding = 20 * this->eps() * (this->S.norm() * xd.norm() + this->e.norm()) / this->e.norm();
    EXPECT_NEAR(double(rep.relative_residual), true_residual, rounding) << limit << " iterations";
  }
}

// The model-decrease test stops at the first iteration i with i (Q_{i-1} - Q_i) <= eta |Q_i|, Q computed
// here directly from the iterates, Q(x) = x^T S x / 2 - e^T x.
TYPED_TEST(PcgSolve, ModelDecreaseTestStopsWhereTheQuadraticModelStalls) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  const double eta = 0.1;
  auto solve = [&](int iterations, double model_tol, PcgReport<T>* rep) {
    std::vector<T> x(nc), Minv(81 * v.m), work(3 * nc);
    EXPECT_EQ((pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(v.m, v.num_pairs(), v.pair_cam.data(), v.diag_pair.data(),
                                                         r.S.data(), r.e.data(), T(1e-30), iterations, x.data(),
                                                         Minv.data(), work.data(), rep, T(model_tol))),
              SbaStatus::kOk);
    const Eigen::VectorXd xd = as_vector(x);
    return 0.5 * xd.dot(this->S * xd) - this->e.dot(xd);
  };
  PcgReport<T> rep{}, full{};
  solve(kMaxIt, eta, &rep);
  solve(kMaxIt, 0.0, &full);
  ASSERT_TRUE(rep.converged);
  const int k = rep.iterations;
  EXPECT_LT(k, full.iterations);
  ASSERT_GE(k, 2);
  PcgReport<T> tmp{};
  const double qk = solve(k, 0.0, &tmp), qk1 = solve(k - 1, 0.0, &tmp), qk2 = solve(k - 2, 0.0, &tmp);
  // Rounding of Q in T: relative eps_T * cond-sized slack on the comparison.
  const double slack = 1e3 * this->eps() * std::abs(qk);
  EXPECT_LE(k * (qk1 - qk), eta * std::abs(qk) + slack) << "stops at " << k;
  if (k - 1 >= 1) {
    EXPECT_GT((k - 1) * (qk2 - qk1), eta * std::abs(qk1) - slack) << "not before " << k;
  }
}

// A block whose Cholesky fails in T falls back to its diagonal (pcg_solve.hpp, the preconditioner): an SPD
// block is inverted exactly as invert_spd does, to the bit; an indefinite one (eigenvalues 1 +- 2 in the
// first two coordinates) gets the inverse of its diagonal with the non-positive entry raised to the floor
// 9 u max_i a_ii; a non-finite diagonal, or one without a positive entry, is refused.
TYPED_TEST(PcgSolve, APreconditionerBlockThatIsNotPositiveDefiniteFallsBackToItsDiagonal) {
  using T = TypeParam;
  T a[81] = {}, inv[81], ref[81];
  for (int i = 0; i < 9; ++i) a[10 * i] = T(i + 1);
  a[1] = a[9] = T(0.5);
  ASSERT_TRUE(invert_spd(a, ref));
  ASSERT_TRUE(invert_preconditioner_block(a, inv));
  for (int e = 0; e < 81; ++e) EXPECT_EQ(inv[e], ref[e]) << e;
  a[1] = a[9] = T(2);  // [[1, 2], [2, 1]]: eigenvalues 3 and -1
  a[10] = T(1);
  a[20] = T(-3);
  ASSERT_FALSE(invert_spd(a, ref));
  ASSERT_TRUE(invert_preconditioner_block(a, inv));
  const T floor = T(9) * std::numeric_limits<T>::epsilon() * T(9);
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < 9; ++c) {
      const T want = r != c ? T(0) : T(1) / (r == 2 ? floor : a[10 * r]);
      EXPECT_EQ(inv[9 * r + c], want) << r << "," << c;
    }
  a[40] = std::numeric_limits<T>::quiet_NaN();
  EXPECT_FALSE(invert_preconditioner_block(a, inv));
  for (int i = 0; i < 9; ++i) a[10 * i] = T(-1);
  EXPECT_FALSE(invert_preconditioner_block(a, inv));
}

TYPED_TEST(PcgSolve, NonPositiveCurvatureAndIndefiniteBlocksAreSingular) {
  using T = TypeParam;
  // Two cameras, S = [[I, 2I], [2I, I]] (eigenvalues 3 and -1): the diagonal blocks are SPD, but with
  // e = (1, -1) the first direction p = e has p^T S p = -2 |e|^2 / 2 < 0.
  const int pair_cam[6] = {0, 0, 0, 1, 1, 1}, diag_pair[2] = {0, 2};
  std::vector<T> S(3 * 81, T(0)), e(18), x(18), Minv(162), work(72);
  for (int i = 0; i < 9; ++i) {
    S[9 * i + i] = T(1);
    S[81 + 9 * i + i] = T(2);
    S[162 + 9 * i + i] = T(1);
    e[i] = T(1);
    e[9 + i] = T(-1);
  }
  PcgReport<T> rep{};
  EXPECT_EQ((pcg_solve<T, 2, 3, 8>(2, 3, pair_cam, diag_pair, S.data(), e.data(), T(1e-6), 8, x.data(), Minv.data(),
                                   work.data(), &rep)),
            SbaStatus::kSingular);
  S[0] = T(-1);  // a diagonal tile that is not positive definite: preconditioned by its diagonal, S still indefinite
  EXPECT_EQ((pcg_solve<T, 2, 3, 8>(2, 3, pair_cam, diag_pair, S.data(), e.data(), T(1e-6), 8, x.data(), Minv.data(),
                                   work.data(), &rep)),
            SbaStatus::kSingular);
}

// The packed form (the PCG tops' kernel) against the template on the same tiles: the same delta_a and
// report to the bit, at every stop (iteration limit, residual test before and after a residual replacement,
// the model test), and its refusals. Sizes as the template's (kMaxCam, kMaxPairs), whole 512-bit words.
template <class T>
struct PackedPcgRun {
  SbaStatus status;
  std::vector<T> x;
  double report[PcgWords<T>::kReport];
};

template <class T>
PackedPcgRun<T> run_packed_pcg(int m, const std::vector<int>& pair_cam, const std::vector<int>& diag_pair,
                               const std::vector<T>& S, const std::vector<T>& e, T tolerance, int max_iterations,
                               T model_tolerance) {
  typedef PcgWords<T> Wd;
  const int pairs = static_cast<int>(pair_cam.size() / 2);
  std::vector<AxiWord512<T>> s(static_cast<std::size_t>(Wd::kTile) * kMaxPairs), ew(Wd::kCamera * kMaxCam),
      minv(Wd::kTile * kMaxCam), xw(Wd::kCamera * kMaxCam);
  pack_blocks<T, 81, kMaxPairs>(pairs, S.data(), s.data());
  pack_blocks<T, 9, kMaxCam>(m, e.data(), ew.data());
  std::vector<int> pc(2 * kMaxPairs, 0), dp(kMaxCam, 0);
  std::copy(pair_cam.begin(), pair_cam.end(), pc.begin());
  std::copy(diag_pair.begin(), diag_pair.end(), dp.begin());
  PackedPcgRun<T> run{};
  run.status = pcg_solve_packed<T, kMaxCam, kMaxPairs, kMaxIt>(m, pairs, pc.data(), dp.data(), s.data(), ew.data(),
                                                               tolerance, max_iterations, model_tolerance,
                                                               minv.data(), xw.data(), run.report);
  run.x.resize(9 * static_cast<std::size_t>(m));
  unpack_blocks<T, 9, kMaxCam>(m, xw.data(), run.x.data());
  return run;
}

TYPED_TEST(PcgSolve, PackedFormIsTheTemplateBitForBit) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  struct Stop {
    T tolerance;
    int max_iterations;
    T model_tolerance;
  };
  // 3 iterations (the limit), a loose residual test, 40 iterations through three residual replacements (or
  // to the tight test), the model test.
  const Stop stops[] = {{T(1e-30), 3, T(0)}, {T(1e-2), kMaxIt, T(0)}, {T(1e-30), 40, T(0)}, {T(1e-30), kMaxIt, T(0.1)}};
  for (const Stop& stop : stops) {
    std::vector<T> x(nc), Minv(81 * v.m), work(3 * nc);
    PcgReport<T> rep{};
    const SbaStatus want = pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(
        v.m, v.num_pairs(), v.pair_cam.data(), v.diag_pair.data(), r.S.data(), r.e.data(), stop.tolerance,
        stop.max_iterations, x.data(), Minv.data(), work.data(), &rep, stop.model_tolerance);
    const PackedPcgRun<T> got = run_packed_pcg<T>(v.m, v.pair_cam, v.diag_pair, r.S, r.e, stop.tolerance,
                                                  stop.max_iterations, stop.model_tolerance);
    SCOPED_TRACE(stop.max_iterations);
    ASSERT_EQ(want, SbaStatus::kOk);
    EXPECT_EQ(got.status, want);
    EXPECT_EQ(got.x, x);
    EXPECT_EQ(got.report[0], double(rep.iterations));
    EXPECT_EQ(got.report[1], double(rep.relative_residual));
    EXPECT_EQ(got.report[2], rep.converged ? 1.0 : 0.0);
    EXPECT_GT(rep.iterations, 0);
  }
  // A zero right-hand side: no iteration, converged, delta_a 0.
  const PackedPcgRun<T> zero =
      run_packed_pcg<T>(v.m, v.pair_cam, v.diag_pair, r.S, std::vector<T>(nc, T(0)), T(1e-6), kMaxIt, T(0));
  EXPECT_EQ(zero.status, SbaStatus::kOk);
  EXPECT_EQ(zero.x, std::vector<T>(nc, T(0)));
  EXPECT_EQ(zero.report[0], 0.0);
  EXPECT_EQ(zero.report[2], 1.0);
}

TYPED_TEST(PcgSolve, PackedFormRefusesWhatTheTopsCannotHold) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const T tol = T(1e-4);
  EXPECT_EQ(run_packed_pcg<T>(v.m, v.pair_cam, v.diag_pair, r.S, r.e, tol, kMaxIt + 1, T(0)).status,
            SbaStatus::kTooLarge);
  EXPECT_EQ(run_packed_pcg<T>(v.m, v.pair_cam, v.diag_pair, r.S, r.e, tol, -1, T(0)).status, SbaStatus::kTooLarge);
  // A pair below the diagonal, a column outside the problem, a diagonal index naming an off-diagonal tile.
  std::vector<int> below = v.pair_cam;
  const int off = [&] {
    for (int t = 0; t < v.num_pairs(); ++t)
      if (v.pair_cam[2 * t] != v.pair_cam[2 * t + 1]) return t;
    return -1;
  }();
  ASSERT_GE(off, 0);
  std::swap(below[2 * off], below[2 * off + 1]);
  EXPECT_EQ(run_packed_pcg<T>(v.m, below, v.diag_pair, r.S, r.e, tol, kMaxIt, T(0)).status, SbaStatus::kBadLayout);
  std::vector<int> outside = v.pair_cam;
  outside[2 * off + 1] = v.m;
  EXPECT_EQ(run_packed_pcg<T>(v.m, outside, v.diag_pair, r.S, r.e, tol, kMaxIt, T(0)).status, SbaStatus::kBadLayout);
  std::vector<int> diag = v.diag_pair;
  diag[v.pair_cam[2 * off]] = off;
  EXPECT_EQ(run_packed_pcg<T>(v.m, v.pair_cam, diag, r.S, r.e, tol, kMaxIt, T(0)).status, SbaStatus::kBadLayout);
  diag[0] = v.num_pairs();
  EXPECT_EQ(run_packed_pcg<T>(v.m, v.pair_cam, diag, r.S, r.e, tol, kMaxIt, T(0)).status, SbaStatus::kBadLayout);
}

TYPED_TEST(PcgSolve, AllocatesNothing) {
  using T = TypeParam;
  const auto& v = this->vis;
  const auto& r = this->pass;
  const int nc = 9 * v.m;
  std::vector<T> x(nc), Minv(81 * v.m), work(3 * nc), abp(kJBlock * v.nnz), acc(nc);
  const std::vector<int> point_cam = this->point_cameras();
  PcgReport<T> rep{};
  const std::size_t before = lmhls::test::allocation_count();
  const SbaStatus a = pcg_solve<T, kMaxCam, kMaxPairs, kMaxIt>(v.m, v.num_pairs(), v.pair_cam.data(),
                                                               v.diag_pair.data(), r.S.data(), r.e.data(), T(1e-6),
                                                               kMaxIt, x.data(), Minv.data(), work.data(), &rep);
  const SbaStatus b = pcg_solve_matrix_free<T, kMaxCam, kMaxPts, kMaxObs, kMaxIt>(
      v.m, v.n, v.cam_ptr.data(), v.obs_point.data(), v.point_ptr.data(), v.point_obs.data(), point_cam.data(),
      r.Us.data(), r.A.data(), r.B.data(), r.Vi.data(), r.e.data(), T(1e-6), kMaxIt, x.data(), Minv.data(),
      work.data(), abp.data(), acc.data(), &rep);
  const std::size_t after = lmhls::test::allocation_count();
  EXPECT_EQ(a, SbaStatus::kOk);
  EXPECT_EQ(b, SbaStatus::kOk);
  EXPECT_EQ(after, before);
}

}  // namespace
}  // namespace lmhls::sba::test

namespace lmhls::sba::test {
namespace {

// The PCG model: its terms follow from the datapath and the memory model's formulas.
TEST(PcgCycleModel, OnChipTilesAreComputeBoundAndLargeProblemsStreamFromDram) {
  using Fpu = Kintex7Fpu200<float>;
  // 20 cameras, 60 tiles: everything on chip, the product is 9 clocks per tile plus its pipeline.
  const PcgCycleReport small = pcg_cycles<float>(20, 60);
  EXPECT_TRUE(small.vectors_on_chip && small.s_on_chip && small.blocks_on_chip);
  EXPECT_FALSE(small.product.bandwidth_bound());
  EXPECT_GE(small.product.compute_cycles, 9 * 60);
  EXPECT_LE(small.product.compute_cycles, 9 * 60 + 20 + 100);
  EXPECT_EQ(small.product.dram_cycles, dram_cycles<Kc705Memory>(60 * 8, Fpu::kClockMHz));  // indices only
  // 3000 cameras, 270000 tiles (a photo collection): S cannot be on chip; the product streams
  // 81 words + 2 indices per tile from DDR and is DRAM-bound.
  const PcgCycleReport big = pcg_cycles<double>(3000, 270000);
  EXPECT_TRUE(big.vectors_on_chip);
  EXPECT_FALSE(big.s_on_chip);
  EXPECT_TRUE(big.product.bandwidth_bound());
  const long bytes = 270000L * (81 * 8 + 8);
  EXPECT_EQ(big.product.dram_cycles, dram_cycles<Kc705Memory>(bytes, 200.0));
  EXPECT_NEAR(big.product.dram_cycles, bytes * 200e6 / (0.7 * 12.8e9), 1.0);
  // Per solve: set-up plus iterations x per-iteration plus one residual replacement (a product and a
  // vector pass, x and e read) per 10 iterations.
  EXPECT_EQ(big.solve_cycles(10.0) - big.solve_cycles(0.0), 10 * big.iteration_cycles + big.reset.cycles());
  EXPECT_GT(big.reset.cycles(), big.product.cycles());
  EXPECT_EQ(big.reset.dram_cycles, dram_cycles<Kc705Memory>(bytes + 2 * 27000 * 8, 200.0));
  EXPECT_EQ(big.iteration_cycles, big.product.cycles() + big.precondition.cycles() + big.vectors.cycles());
  // DSP: 18 multipliers and 18 + L adders dedicated; none when sharing the engine's array.
  EXPECT_EQ(big.dsp_dedicated, 18 * 11 + (18 + 5) * 3);
  EXPECT_EQ(small.dsp_dedicated, 18 * 3 + (18 + 4) * 2);
  EXPECT_EQ(big.dsp_shared_extra, 0);
  // 10000 cameras: the three work vectors (270000 double words) exceed the BRAM budget and go to DDR too.
  EXPECT_FALSE((pcg_cycles<double>(10000, 100000).vectors_on_chip));
}

}  // namespace
}  // namespace lmhls::sba::test

namespace lmhls::sba::test {
namespace {

// The shipped top's model (pcg_top_cycles) counts pcg_solve_packed's loops: the figures by hand for 2
// cameras and 3 tiles in double (La 5, Lm 6, Ld = Ls = 31, L = 5 lanes, tile 11 words, camera 2 words).
TEST(PcgCycleModel, TheTopsModelCountsItsLoopsByHand) {
  const PcgCycleReport r = pcg_top_cycles<double, Kintex7Fpu200<double>, AlveoU55cMemory>(2, 3, 10240);
  EXPECT_EQ((PcgWords<double>::kProductII), 11) << "a tile's words (the read-add-write of q takes 2 + 5 + 1)";
  EXPECT_EQ((PcgWords<float>::kProductII), 7) << "the read-add-write of q: 2 + 4 + 1 clocks over 6 words";
  // inner_product over 18 entries: 4 trips of 5 at II 5, depth 11, then a 3-level fold of the 5 lanes.
  const long dot = (11 + 5 * 3) + 15;
  const long pass = 13 + 17;  // a vector loop at II 1: depth 13, 18 trips
  // Product: q cleared (18 trips), then 3 tiles at II 11, depth 11 + 2 + 6 + 20 + 5 + 1 + 15 = 60.
  EXPECT_EQ(r.product.compute_cycles, 18 + 60 + 2 * 11);
  EXPECT_EQ(r.precondition.compute_cycles, 38 + 11);  // 2 cameras at II 11, depth 11 + 6 + 20 + 1
  // p.q, alpha, update, |r|, x.e, x.r, r.z, beta, the direction.
  EXPECT_EQ(r.vectors.compute_cycles, dot + 31 + pass + dot + 31 + 31 + 2 * dot + dot + 31 + pass);
  EXPECT_EQ(r.iteration_cycles, r.product.cycles() + r.precondition.cycles() + r.vectors.cycles());
  EXPECT_EQ(r.reset.compute_cycles, r.product.compute_cycles + pass);
  // The tiles' 3 x 11 words and the pairs' 3 x 8 bytes against one HBM pseudo channel.
  EXPECT_EQ(r.product.port_cycles, 33);
  EXPECT_EQ(r.product.dram_cycles, dram_cycles<AlveoU55cMemory>(3 * 11 * 64 + 24, 200.0));
  EXPECT_TRUE(r.vectors_on_chip && !r.s_on_chip && !r.blocks_on_chip && r.shipped_top);
  // Its ports' buffers (16 requests of 16 words each way): 1 BRAM18K per 32-bit port (2), 15 per 512-bit
  // one (tiles, e and the blocks read; the blocks and delta_a written: 5), 2 for the 64-bit report.
  EXPECT_EQ(r.bram18k, 2 * 1 + 5 * 15 + 2);
  EXPECT_EQ(r.uram, 5 * 9 * 3) << "five vectors, 9 banks of 10240 words, 4096 a URAM";
  // DSP48: per loop its trip's operations over its II (header of pcg_cycle_model.hpp). Double: multipliers
  // 15 (product) + 8 (blocks) + 5 (inverses) + 3 (update, direction) + 7 (inner products) = 38 of 11 DSP48;
  // adders 19 + 7 + 5 + 3 + 1 + 7 = 42 of 3. Float: 24 + 14 + 5 + 3 + 7 = 53 of 3; 29 + 12 + 5 + 3 + 1 + 7 = 57 of 2.
  EXPECT_EQ(r.dsp_dedicated, 38 * 11 + 42 * 3);
  EXPECT_EQ((pcg_top_dsp<float>()), 53 * 3 + 57 * 2);
  EXPECT_EQ(r.dsp_shared_extra, r.dsp_dedicated) << "a top of its own shares nothing with the engine";
}

}  // namespace
}  // namespace lmhls::sba::test
