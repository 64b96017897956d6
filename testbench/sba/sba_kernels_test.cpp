// Each SBA kernel against the dense reference of sba_test_problem.hpp, in float and double.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <limits>
#include <vector>

#include "hls/sba/augment.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/projection_error.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/s_solve.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/sba_cycle_model.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/ba/reduced_solver.hpp"
#include "sba_test_pass.hpp"
#include "sba_test_problem.hpp"
#include "testbench/common/alloc_counter.hpp"
#include "testbench/common/condition_number.hpp"
#include "testbench/common/temp_dir.hpp"

namespace lmhls::sba::test {
namespace {

template <class T>
Eigen::MatrixXd as_matrix(const T* data, int rows, int cols) {
  Eigen::MatrixXd M(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) M(r, c) = double(data[cols * r + c]);
  return M;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

template <class T>
class SbaKernels : public ::testing::Test {
 protected:
  void SetUp() override {
    problem = visibility_problem();
    vis = ba::build_visibility(problem);
    ref = dense_reference(problem, vis);
  }
  // Tolerance scale: unit roundoff of T times a conditioning allowance. The blocks here are sums of a few
  // dozen products of well-scaled numbers (allowance 1e2); the 1e-11 floor stays above the reference's
  // own error (Richardson central differences in long double, ~1e-13).
  static double tol(double allowance) {
    return std::max(allowance * std::numeric_limits<T>::epsilon(), 1e-11);
  }
  ba::BalProblem problem;
  ba::Visibility vis;
  DenseReference ref;
};

using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(SbaKernels, Scalars);

TYPED_TEST(SbaKernels, LayoutIsCcsAndPairListSkipsDisjointCameras) {
  const auto& v = this->vis;
  ASSERT_EQ(v.cam_ptr.back(), v.nnz);
  for (int j = 0; j < v.m; ++j)
    for (int o = v.cam_ptr[j]; o < v.cam_ptr[j + 1]; ++o) {
      EXPECT_EQ(v.obs_camera[o], j);
      if (o > v.cam_ptr[j]) {
        EXPECT_LT(v.obs_point[o - 1], v.obs_point[o]);
      }
      EXPECT_EQ(this->problem.obs_camera[v.file_obs[o]], j);
      EXPECT_EQ(this->problem.obs_point[v.file_obs[o]], v.obs_point[o]);
    }
  // Pairs listed = nonzero upper blocks of the dense camera-camera part of W V^-1 W^T, i.e. pairs with a
  // common point; terms = sum over points of k (k + 1) / 2.
  Eigen::MatrixXi share = Eigen::MatrixXi::Zero(v.m, v.m);
  long terms = 0;
  for (int i = 0; i < v.n; ++i) {
    const int k = v.point_ptr[i + 1] - v.point_ptr[i];
    terms += k * (k + 1) / 2;
    for (int a = v.point_ptr[i]; a < v.point_ptr[i + 1]; ++a)
      for (int b = v.point_ptr[i]; b < v.point_ptr[i + 1]; ++b)
        share(v.obs_camera[v.point_obs[a]], v.obs_camera[v.point_obs[b]]) = 1;
  }
  EXPECT_EQ(terms, v.num_terms());
  int expected_pairs = 0;
  for (int j = 0; j < v.m; ++j)
    for (int k = j; k < v.m; ++k) expected_pairs += share(j, k);
  EXPECT_EQ(expected_pairs, v.num_pairs());
  for (int p = 0; p < v.num_pairs(); ++p) EXPECT_EQ(share(v.pair_cam[2 * p], v.pair_cam[2 * p + 1]), 1);
  EXPECT_EQ(share(0, 4) + share(0, 5) + share(1, 4) + share(1, 5) + share(2, 4) + share(2, 5) + share(3, 5), 0);
}

TYPED_TEST(SbaKernels, ProjectionErrorAndCostMatchReference) {
  using T = TypeParam;
  const auto r = run_pass<T>(this->problem, this->vis, 1e-3, JacobianMode::kAnalytic);
  Eigen::VectorXd err(r.err.size());
  for (std::size_t k = 0; k < r.err.size(); ++k) err[k] = double(r.err[k]);
  // Errors are differences of ~100 px predictions: absolute rounding ~ eps * 100 * a few.
  EXPECT_LT((err - this->ref.eps).cwiseAbs().maxCoeff(), 1e3 * std::numeric_limits<T>::epsilon() * 100);
  EXPECT_NEAR(double(r.cost), 0.5 * this->ref.eps.squaredNorm(), this->tol(1e2) * 0.5 * this->ref.eps.squaredNorm());
  EXPECT_NEAR(double(r.cost), ba::bal_cost(this->problem), this->tol(1e2) * ba::bal_cost(this->problem));
}

TYPED_TEST(SbaKernels, JacobianBlocksMatchDenseJacobian) {
  using T = TypeParam;
  for (JacobianMode mode : {JacobianMode::kAnalytic, JacobianMode::kCentralDifference}) {
    const auto r = run_pass<T>(this->problem, this->vis, 1e-3, mode);
    const auto& v = this->vis;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2 * v.nnz, 9 * v.m + 3 * v.n);
    for (int o = 0; o < v.nnz; ++o) {
      J.block(2 * o, 9 * v.obs_camera[o], 2, 9) = as_matrix(&r.A[18 * o], 2, 9);
      J.block(2 * o, 9 * v.m + 3 * v.obs_point[o], 2, 3) = as_matrix(&r.B[6 * o], 2, 3);
    }
    // Analytic: rounding of a chain of ~30 operations. Central differences: truncation and rounding
    // ~ eps^(2/3) relative (h = eps^(1/3) scaled), times a derivative-size allowance.
    const double tol = mode == JacobianMode::kAnalytic
                           ? this->tol(1e2)
                           : 1e2 * std::pow(double(std::numeric_limits<T>::epsilon()), 2.0 / 3.0);
    EXPECT_LT(rel(J, this->ref.J), tol) << "mode " << int(mode);
    // Per column too, so a small column (k2) cannot hide behind the big ones. Central differences also
    // carry rounding eps * |x^| / h absolute, h = eps^(1/3) for |parameter| <= 1.
    double xmax = 0;
    for (T x : r.pred) xmax = std::max(xmax, std::abs(double(x)));
    const double fd_floor = mode == JacobianMode::kAnalytic
                                ? 0.0
                                : 10 * std::pow(double(std::numeric_limits<T>::epsilon()), 2.0 / 3.0) * xmax;
    for (int c = 0; c < J.cols(); ++c)
      EXPECT_LT((J.col(c) - this->ref.J.col(c)).norm(), tol * this->ref.J.col(c).norm() * 10 + fd_floor)
          << "column " << c << " mode " << int(mode);
  }
}

TYPED_TEST(SbaKernels, SmallAndZeroRotationJacobian) {
  using T = TypeParam;
  // Rotations around the series threshold (theta^2 = 1e-4) and zero: analytic vs long-double reference.
  for (double theta : {0.0, 1e-7, 3e-3, 9.9e-3, 1.01e-2, 0.5, 3.0}) {
    long double cam[9] = {0.6L * theta, -0.48L * theta, 0.64L * theta, 0.1L, -0.2L, -8.0L, 480.0L, 0.02L, -0.003L};
    long double X[3] = {0.5L, -0.3L, 0.8L};
    T camT[9], XT[3], A[18], B[6];
    for (int k = 0; k < 9; ++k) camT[k] = T(cam[k]);
    for (int k = 0; k < 3; ++k) XT[k] = T(X[k]);
    jacobian_blocks_analytic(camT, XT, A, B);
    double max_err = 0, max_val = 0;
    for (int k = 0; k < 12; ++k) {
      long double* par = k < 9 ? &cam[k] : &X[k - 9];
      const long double save = *par, h = 1e-7L * (std::fabs(save) > 1 ? std::fabs(save) : 1.0L);
      long double xp[2], xm[2];
      *par = save + h;
      project_point(cam, X, xp);
      *par = save - h;
      project_point(cam, X, xm);
      *par = save;
      for (int r = 0; r < 2; ++r) {
        const double d = double((xp[r] - xm[r]) / (2 * h));
        const double got = k < 9 ? double(A[9 * r + k]) : double(B[3 * r + k - 9]);
        max_err = std::max(max_err, std::abs(got - d));
        max_val = std::max(max_val, std::abs(d));
      }
    }
    EXPECT_LT(max_err / max_val, this->tol(1e2)) << "theta " << theta;
  }
}

TYPED_TEST(SbaKernels, NormalBlocksAndGradientsMatchJtJ) {
  using T = TypeParam;
  const auto r = run_pass<T>(this->problem, this->vis, 1e-3, JacobianMode::kAnalytic);
  const auto& v = this->vis;
  const auto& H = this->ref.H;
  const int m = v.m;
  for (int j = 0; j < m; ++j)
    EXPECT_LT(rel(as_matrix(&r.U[81 * j], 9, 9), H.block(9 * j, 9 * j, 9, 9)), this->tol(1e3)) << "U " << j;
  for (int i = 0; i < v.n; ++i)
    EXPECT_LT(rel(as_matrix(&r.V[9 * i], 3, 3), H.block(9 * m + 3 * i, 9 * m + 3 * i, 3, 3)), this->tol(1e3))
        << "V " << i;
  for (int o = 0; o < v.nnz; ++o)
    EXPECT_LT(rel(as_matrix(&r.W[27 * o], 9, 3), H.block(9 * v.obs_camera[o], 9 * m + 3 * v.obs_point[o], 9, 3)),
              this->tol(1e3))
        << "W " << o;
  Eigen::VectorXd g(9 * m + 3 * v.n);
  for (int k = 0; k < 9 * m; ++k) g[k] = double(r.ea[k]);
  for (int k = 0; k < 3 * v.n; ++k) g[9 * m + k] = double(r.eb[k]);
  // The gradient is a sum of terms of both signs that nearly cancel near convergence: relative to the
  // sum of magnitudes |J|^T |eps|.
  const Eigen::VectorXd scale = this->ref.J.cwiseAbs().transpose() * this->ref.eps.cwiseAbs();
  EXPECT_LT(((g - this->ref.g).cwiseAbs().array() / scale.array()).maxCoeff(), this->tol(1e3));
}

TYPED_TEST(SbaKernels, STilesMatchDenseSchurComplement) {
  using T = TypeParam;
  for (DampingMode damping : {DampingMode::kDiagonal, DampingMode::kAdditive}) {
    const double mu = damping == DampingMode::kDiagonal ? 1e-2 : 10.0;
    const auto r = run_pass<T>(this->problem, this->vis, mu, JacobianMode::kAnalytic, damping);
    const auto& v = this->vis;
    const int m = v.m, nc = 9 * m;
    Eigen::MatrixXd Hs = this->ref.H;
    for (int d = 0; d < Hs.rows(); ++d)
      Hs(d, d) += damping == DampingMode::kAdditive ? mu : mu * std::max(this->ref.H(d, d), 1e-6);
    const Eigen::MatrixXd Hpp = Hs.bottomRightCorner(Hs.rows() - nc, Hs.cols() - nc);
    const Eigen::MatrixXd Hcp = Hs.topRightCorner(nc, Hs.cols() - nc);
    const Eigen::MatrixXd S = Hs.topLeftCorner(nc, nc) - Hcp * Hpp.llt().solve(Hcp.transpose());
    Eigen::MatrixXd Sk = Eigen::MatrixXd::Zero(nc, nc);
    for (int p = 0; p < v.num_pairs(); ++p)
      Sk.block(9 * v.pair_cam[2 * p], 9 * v.pair_cam[2 * p + 1], 9, 9) = as_matrix(&r.S[81 * p], 9, 9);
    const Eigen::MatrixXd Su = S.triangularView<Eigen::Upper>();
    const Eigen::MatrixXd Sku = Sk.triangularView<Eigen::Upper>();
    // S = U* - W V*^-1 W^T subtracts nearly equal terms; relative to |U*| the error is rounding times
    // the conditioning of the 3x3 V* blocks (a few hundred here), hence the 1e4 allowance in float and
    // the long-double reference's 1e-10 floor in double.
    const double scale = Hs.topLeftCorner(nc, nc).norm();
    EXPECT_LT((Sku - Su).norm() / scale, this->tol(1e4)) << "damping " << int(damping);
    // Blocks of cameras that share no point are exactly zero in the dense S and never written by the engine.
    for (auto [j, k] : {std::pair{0, 4}, {0, 5}, {1, 4}, {1, 5}, {2, 4}, {2, 5}, {3, 5}}) {
      EXPECT_LT(S.block(9 * j, 9 * k, 9, 9).norm(), 1e-12 * scale);
      EXPECT_EQ(Sk.block(9 * j, 9 * k, 9, 9).norm(), 0.0);
    }
  }
}

TYPED_TEST(SbaKernels, StepMatchesDenseAugmentedSolve) {
  using T = TypeParam;
  const double mu = 1e-2;
  const auto r = run_pass<T>(this->problem, this->vis, mu, JacobianMode::kAnalytic);
  ASSERT_TRUE(r.solved);
  const auto& v = this->vis;
  const Eigen::MatrixXd Hs = damped(this->ref.H, mu);
  const Eigen::VectorXd delta = Hs.ldlt().solve(this->ref.g);
  Eigen::VectorXd d(delta.size());
  for (int k = 0; k < 9 * v.m; ++k) d[k] = double(r.da[k]);
  for (int k = 0; k < 3 * v.n; ++k) d[9 * v.m + k] = double(r.db[k]);
  // Backward-stable solves: relative error ~ cond(H*) * eps. cond(H*) is ~1e6 for this damping, so float
  // only resolves delta to ~1e-1 while double stays near 1e-9; the residual of the augmented system is
  // the sharper test and is checked relative to |H*| |delta|.
  const double cond = lmhls::test::condition_number(Hs);
  EXPECT_LT(rel(d, delta), std::max(cond * 10 * std::numeric_limits<T>::epsilon(), 1e-9)) << "cond " << cond;
  EXPECT_LT((Hs * d - this->ref.g).norm() / (Hs.norm() * d.norm()), this->tol(1e3));
}

TYPED_TEST(SbaKernels, SparseAndDenseReducedSolversAgree) {
  using T = TypeParam;
  const auto r = run_pass<T>(this->problem, this->vis, 1e-2, JacobianMode::kAnalytic);
  ba::ReducedSolver<T> sparse(ba::SolverKind::kSparse, this->vis);
  std::vector<T> da(r.da.size());
  ASSERT_TRUE(sparse.solve(r.S.data(), r.e.data(), da.data()));
  double num = 0, den = 0;
  for (std::size_t k = 0; k < da.size(); ++k) {
    num += double(da[k] - r.da[k]) * double(da[k] - r.da[k]);
    den += double(r.da[k]) * double(r.da[k]);
  }
  // Same system, two factorizations: differences are cond(S) * eps-sized (cond(S) <= cond(H*) ~1e6).
  EXPECT_LT(std::sqrt(num / den), std::max(1e7 * std::numeric_limits<T>::epsilon(), 1e-8));
}

// A factorisation that fails is an expected LM event (the step is rejected, the damping grows), so CHOLMOD
// must not print its "not positive definite" warning into the user's log. -S is negative definite: the
// sparse solver refuses it, and nothing appears on stdout or stderr while it does (both redirected to a
// file for the call).
TYPED_TEST(SbaKernels, SparseSolverRefusesAnIndefiniteSystemSilently) {
  using T = TypeParam;
  const auto r = run_pass<T>(this->problem, this->vis, 1e-2, JacobianMode::kAnalytic);
  std::vector<T> negated(r.S.size());
  for (std::size_t k = 0; k < negated.size(); ++k) negated[k] = -r.S[k];
  ba::ReducedSolver<T> sparse(ba::SolverKind::kSparse, this->vis);
  std::vector<T> da(r.da.size());
  const lmhls::test::TempDir dir("cholmod_quiet");
  const std::string path = dir / "printed.txt";
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  std::fflush(stdout);
  std::fflush(stderr);
  const int saved_out = dup(1), saved_err = dup(2);
  dup2(fd, 1);
  dup2(fd, 2);
  const bool solved = sparse.solve(negated.data(), r.e.data(), da.data());
  std::fflush(stdout);
  std::fflush(stderr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  const off_t printed = lseek(fd, 0, SEEK_END);
  close(fd);
  EXPECT_FALSE(solved);
  EXPECT_EQ(printed, 0) << "the sparse solver printed while refusing an indefinite system";
  ASSERT_TRUE(sparse.solve(r.S.data(), r.e.data(), da.data())) << "and it still solves the definite one after";
}

TYPED_TEST(SbaKernels, SSolveMatchesEigenAtAwkwardSizes) {
  using T = TypeParam;
  constexpr int kMaxDim = 64;
  std::srand(5);
  for (int dim : {1, 8, 9, 10, 45, 64}) {
    // SPD with condition ~1e2: M M^T / dim + I.
    const Eigen::MatrixXd M = Eigen::MatrixXd::Random(dim, dim);
    const Eigen::MatrixXd A = M * M.transpose() / dim + Eigen::MatrixXd::Identity(dim, dim);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(dim);
    const Eigen::VectorXd x = A.llt().solve(b);
    std::vector<T> S(kMaxDim * kMaxDim, T(0)), rhs(kMaxDim, T(0));
    for (int r = 0; r < dim; ++r) {
      rhs[r] = T(b[r]);
      for (int c = 0; c < dim; ++c) S[r * dim + c] = c >= r ? T(A(r, c)) : T(-999);  // lower must be ignored
    }
    SbaStatus st;
    {
      lmhls::test::AllocationScope scope;
      st = s_solve<T, kMaxDim>(dim, S.data(), rhs.data());
      EXPECT_EQ(scope.count(), 0u);
    }
    ASSERT_EQ(st, SbaStatus::kOk) << dim;
    Eigen::VectorXd got(dim);
    for (int r = 0; r < dim; ++r) got[r] = double(rhs[r]);
    // Cholesky is backward stable: forward error <= cond(A) * c(dim) * eps, cond <= ~1e2 here.
    EXPECT_LT(rel(got, x), 1e2 * dim * std::numeric_limits<T>::epsilon()) << "dim " << dim;
  }
  // Indefinite: kSingular. Larger than the maximum: kTooLarge.
  T bad[4] = {1, 2, 2, 1}, r2[2] = {1, 1};
  EXPECT_EQ((s_solve<T, 2>(2, bad, r2)), SbaStatus::kSingular);
  EXPECT_EQ((s_solve<T, 1>(2, bad, r2)), SbaStatus::kTooLarge);
}

TYPED_TEST(SbaKernels, KernelReducedSolverAgreesWithDense) {
  using T = TypeParam;
  const auto r = run_pass<T>(this->problem, this->vis, 1e-2, JacobianMode::kAnalytic);
  ba::ReducedSolver<T> kernel(ba::SolverKind::kKernel, this->vis);
  std::vector<T> da(r.da.size());
  ASSERT_TRUE(kernel.solve(r.S.data(), r.e.data(), da.data()));
  ASSERT_TRUE(kernel.solve(r.S.data(), r.e.data(), da.data()));  // twice: the factor must not leak into reuse
  double num = 0, den = 0;
  for (std::size_t k = 0; k < da.size(); ++k) {
    num += double(da[k] - r.da[k]) * double(da[k] - r.da[k]);
    den += double(r.da[k]) * double(r.da[k]);
  }
  EXPECT_LT(std::sqrt(num / den), std::max(1e7 * std::numeric_limits<T>::epsilon(), 1e-8));
}

TYPED_TEST(SbaKernels, STileEngineAllocatesNothingAndChecksSizes) {
  using T = TypeParam;
  auto r = run_pass<T>(this->problem, this->vis, 1e-2, JacobianMode::kAnalytic);
  const auto& v = this->vis;
  std::vector<T> S2(r.S.size(), T(-1));
  SbaStatus st;
  {
    lmhls::test::AllocationScope scope;
    st = s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, kMaxTerms>(v.m, v.num_pairs(), v.pair_cam.data(),
                                                                  v.pair_ptr.data(), v.term_y.data(),
                                                                  v.term_w.data(), r.Us.data(), r.Y.data(),
                                                                  r.W.data(), S2.data());
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_EQ(st, SbaStatus::kOk);
  EXPECT_EQ(S2, r.S);  // deterministic
  // The fold width changes the schedule, not the arithmetic (same lane trees per cell): identical tiles.
  std::vector<T> S4(r.S.size()), S5(r.S.size());
  EXPECT_EQ((s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, kMaxTerms, kCnp, Kintex7Fpu200<T>, 1>(
                v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                r.Us.data(), r.Y.data(), r.W.data(), S4.data())),
            SbaStatus::kOk);
  EXPECT_EQ((s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, kMaxTerms, kCnp, Kintex7Fpu200<T>, 81>(
                v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                r.Us.data(), r.Y.data(), r.W.data(), S5.data())),
            SbaStatus::kOk);
  EXPECT_EQ(S4, r.S);
  EXPECT_EQ(S5, r.S);
  // A shared-multiplier variant (a term every 3 clocks, 2 lanes instead of L) only regroups the sums:
  // equal to rounding (a few ulps of the largest |Y W^T| term sums).
  std::vector<T> S6(r.S.size());
  EXPECT_EQ((s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, kMaxTerms, kCnp, Kintex7Fpu200<T>, 9, 3>(
                v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                r.Us.data(), r.Y.data(), r.W.data(), S6.data())),
            SbaStatus::kOk);
  double diff = 0, norm = 0;
  for (std::size_t q = 0; q < S6.size(); ++q) {
    diff = std::max(diff, std::abs(double(S6[q]) - double(r.S[q])));
    norm = std::max(norm, std::abs(double(r.S[q])));
  }
  EXPECT_LT(diff, 1e3 * std::numeric_limits<T>::epsilon() * norm);
  // One pair fewer than needed in the maxima: rejected, nothing written.
  std::vector<T> S3(r.S.size(), T(-1));
  constexpr int kTooFewPairs = 5;
  ASSERT_GT(v.num_pairs(), kTooFewPairs);
  EXPECT_EQ((s_tile_engine<T, kMaxCam, kMaxObs, kTooFewPairs, kMaxTerms>(
                v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                r.Us.data(), r.Y.data(), r.W.data(), S3.data())),
            SbaStatus::kTooLarge);
  EXPECT_EQ(S3, std::vector<T>(r.S.size(), T(-1)));
  EXPECT_EQ((s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, 10>(v.m, v.num_pairs(), v.pair_cam.data(),
                                                                v.pair_ptr.data(), v.term_y.data(),
                                                                v.term_w.data(), r.Us.data(), r.Y.data(),
                                                                r.W.data(), S3.data())),
            SbaStatus::kTooLarge);
}

TYPED_TEST(SbaKernels, SingularVStarIsReported) {
  using T = TypeParam;
  T V[18] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 1, 1, 0, 0, 0, 1};  // second block singular
  T Vi[18];
  EXPECT_EQ((v_inverse<T, 2>(2, V, Vi)), SbaStatus::kSingular);
  EXPECT_EQ((v_inverse<T, 1>(2, V, Vi)), SbaStatus::kTooLarge);
}

TYPED_TEST(SbaKernels, EveryKernelPassAllocatesNothing) {
  using T = TypeParam;
  // Buffers prepared by one pass; the second pass of all kernels (not the host solver) under the counter.
  auto r = run_pass<T>(this->problem, this->vis, 1e-2, JacobianMode::kAnalytic);
  const auto& v = this->vis;
  const int m = v.m, n = v.n, nnz = v.nnz;
  CostSum cost;
  lmhls::test::AllocationScope scope;
  projection_error<T, kMaxCam, kMaxPts, kMaxObs>(m, n, v.cam_ptr.data(), v.obs_point.data(), r.cams.data(),
                                                 r.pts.data(), r.meas.data(), r.pred.data(), r.err.data(), &cost);
  for (JacobianMode mode : {JacobianMode::kAnalytic, JacobianMode::kCentralDifference})
    jacobian<T, kMaxCam, kMaxPts, kMaxObs>(m, n, v.cam_ptr.data(), v.obs_point.data(), r.cams.data(), r.pts.data(),
                                           mode, r.A.data(), r.B.data());
  compute_u<T, kMaxCam, kMaxObs>(m, v.cam_ptr.data(), r.A.data(), r.U.data());
  compute_v<T, kMaxPts, kMaxObs>(n, v.point_ptr.data(), v.point_obs.data(), r.B.data(), r.V.data());
  compute_w<T, kMaxObs>(nnz, r.A.data(), r.B.data(), r.W.data());
  compute_eps_a<T, kMaxCam, kMaxObs>(m, v.cam_ptr.data(), r.A.data(), r.err.data(), r.ea.data());
  compute_eps_b<T, kMaxPts, kMaxObs>(n, v.point_ptr.data(), v.point_obs.data(), r.B.data(), r.err.data(),
                                     r.eb.data());
  augment_blocks<T, kMaxCam, 9>(m, r.U.data(), T(0.01), DampingMode::kDiagonal, T(1e-6), T(1e30), r.Us.data());
  augment_blocks<T, kMaxPts, 3>(n, r.V.data(), T(0.01), DampingMode::kDiagonal, T(1e-6), T(1e30), r.Vs.data());
  v_inverse<T, kMaxPts>(n, r.Vs.data(), r.Vi.data());
  y_blocks<T, kMaxPts, kMaxObs>(nnz, v.obs_point.data(), r.W.data(), r.Vi.data(), r.Y.data());
  s_tile_engine<T, kMaxCam, kMaxObs, kMaxPairs, kMaxTerms>(m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(),
                                                           v.term_y.data(), v.term_w.data(), r.Us.data(),
                                                           r.Y.data(), r.W.data(), r.S.data());
  reduced_rhs<T, kMaxCam, kMaxPts, kMaxObs>(m, v.cam_ptr.data(), v.obs_point.data(), r.ea.data(), r.Y.data(),
                                            r.eb.data(), r.e.data());
  back_substitution<T, kMaxPts, kMaxCam, kMaxObs>(n, v.point_ptr.data(), v.point_obs.data(), v.obs_camera.data(),
                                                  r.W.data(), r.Vi.data(), r.eb.data(), r.da.data(), r.db.data());
  EXPECT_EQ(scope.count(), 0u);
}

// Properties of the S-tile cycle model on hand-made layouts (one camera, one diagonal tile of t terms).
long one_tile_cycles(long terms) {
  const int cam_ptr[2] = {0, 1}, point_ptr[2] = {0, 1};
  const int pair_ptr[2] = {0, static_cast<int>(terms)};
  return sba_iteration_cycles<Kintex7Fpu200<double>>(1, 1, cam_ptr, point_ptr, 1, pair_ptr).engine_cycles;
}

TEST(SbaCycleModel, EngineTakesOneTermPerClockAndUtilisationApproachesOne) {
  // II = 1: each extra term costs exactly one cycle; the fixed per-tile cost is the drain and fold.
  EXPECT_EQ(one_tile_cycles(101) - one_tile_cycles(100), 1);
  EXPECT_EQ(one_tile_cycles(5000) - one_tile_cycles(1000), 4000);
  const long fixed = one_tile_cycles(1) - 1;
  EXPECT_GT(fixed, 0);
  // Utilisation terms / cycles: low for tiny tiles, above 0.99 for long ones.
  EXPECT_LT(1.0 / one_tile_cycles(1), 0.1);
  EXPECT_GT(100000.0 / one_tile_cycles(100000), 0.99);
  // A wider fold is never slower.
  const int cam_ptr[2] = {0, 1}, point_ptr[2] = {0, 1}, pair_ptr[2] = {0, 50};
  const long f1 = sba_iteration_cycles<Kintex7Fpu200<double>, 1>(1, 1, cam_ptr, point_ptr, 1, pair_ptr).engine_cycles;
  const long f9 = sba_iteration_cycles<Kintex7Fpu200<double>, 9>(1, 1, cam_ptr, point_ptr, 1, pair_ptr).engine_cycles;
  EXPECT_EQ(f1 - f9, 81 - 9);
  // TermII clocks per term, and the DSP estimate falls with the sharing.
  const auto ii1 = sba_iteration_cycles<Kintex7Fpu200<double>, 9, 1>(1, 1, cam_ptr, point_ptr, 1, pair_ptr);
  const auto ii6 = sba_iteration_cycles<Kintex7Fpu200<double>, 9, 6>(1, 1, cam_ptr, point_ptr, 1, pair_ptr);
  const int pair_ptr2[2] = {0, 51};
  const auto ii6b = sba_iteration_cycles<Kintex7Fpu200<double>, 9, 6>(1, 1, cam_ptr, point_ptr, 1, pair_ptr2);
  EXPECT_EQ(ii6b.engine_cycles - ii6.engine_cycles, 6);
  EXPECT_LT(ii6.engine_dsp, ii1.engine_dsp / 4);
  EXPECT_EQ(ii1.mac_units, 243);
  EXPECT_EQ(ii6.mac_units, 41);
}

}  // namespace
}  // namespace lmhls::sba::test
