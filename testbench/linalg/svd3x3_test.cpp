// 3x3 Jacobi SVD (hls/linalg/svd3x3_jacobi.hpp) against Eigen's JacobiSVD in double.
//
// Tolerances: a backward-stable SVD has singular values within c * eps * sigma_1 of the exact ones and
// reconstructs A to c * eps * |A|; for 3x3 with 6 sweeps c ~ 10 is generous yet fails on any real error
// (a wrong rotation shows up at O(1)).
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hls/linalg/svd3x3_jacobi.hpp"
#include "hls/rfm/rfm_correction.hpp"

namespace {

template <class T>
Eigen::Matrix3d run_svd(const Eigen::Matrix3d& A, Eigen::Vector3d& sigma, Eigen::Matrix3d& U, Eigen::Matrix3d& V) {
  T a[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[r][c] = T(A(r, c));
  lmhls::Svd3<T> svd;
  lmhls::svd3x3_jacobi(a, svd);
  T u[3][3];
  lmhls::svd3x3_left_vectors(svd, u);
  for (int k = 0; k < 3; ++k) sigma(k) = double(svd.sigma[k]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      U(r, c) = double(u[r][c]);
      V(r, c) = double(svd.V[r][c]);
    }
  return U * sigma.asDiagonal() * V.transpose();
}

template <class T>
void check_against_eigen(const Eigen::Matrix3d& A, const char* what) {
  const double eps = std::numeric_limits<T>::epsilon();
  Eigen::Vector3d sigma;
  Eigen::Matrix3d U, V;
  const Eigen::Matrix3d R = run_svd<T>(A, sigma, U, V);
  const Eigen::Vector3d ref = Eigen::JacobiSVD<Eigen::Matrix3d>(A).singularValues();
  const double tol = 16 * eps * ref(0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sigma(k), ref(k), tol) << what << " sigma_" << k;
  EXPECT_GE(sigma(0), sigma(1)) << what;
  EXPECT_GE(sigma(1), sigma(2)) << what;
  EXPECT_LE((R - A).norm(), 16 * eps * A.norm()) << what << " reconstruction";
  EXPECT_LE((V.transpose() * V - Eigen::Matrix3d::Identity()).norm(), 16 * eps) << what << " V orthogonal";
  EXPECT_LE((U.transpose() * U - Eigen::Matrix3d::Identity()).norm(), 64 * eps) << what << " U orthogonal";
}

Eigen::Matrix3d with_singular_values(std::mt19937& rng, double s1, double s2, double s3) {
  std::normal_distribution<double> n;
  Eigen::Matrix3d G;
  for (int k = 0; k < 9; ++k) G(k / 3, k % 3) = n(rng);
  const Eigen::Matrix3d Q1 = Eigen::HouseholderQR<Eigen::Matrix3d>(G).householderQ();
  for (int k = 0; k < 9; ++k) G(k / 3, k % 3) = n(rng);
  const Eigen::Matrix3d Q2 = Eigen::HouseholderQR<Eigen::Matrix3d>(G).householderQ();
  return Q1 * Eigen::Vector3d(s1, s2, s3).asDiagonal() * Q2.transpose();
}

template <class T>
void run_suite() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d A;
    for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = n(rng);
    check_against_eigen<T>(A, "random");
  }
  for (int trial = 0; trial < 50; ++trial) {
    check_against_eigen<T>(with_singular_values(rng, 1, 1e-3, 1e-6), "ill-conditioned");
    check_against_eigen<T>(with_singular_values(rng, 1, 0.5, 0), "rank 2");
    check_against_eigen<T>(with_singular_values(rng, 3, 0, 0), "rank 1");
    check_against_eigen<T>(with_singular_values(rng, 2, 2, 0.5), "repeated sigma_1 = sigma_2");
    check_against_eigen<T>(with_singular_values(rng, 1, 1, 1), "orthogonal (all equal)");
  }
  check_against_eigen<T>(Eigen::Matrix3d::Zero(), "zero");
  check_against_eigen<T>(Eigen::Vector3d(3, 2, 1).asDiagonal(), "diagonal");
}

TEST(Svd3x3, MatchesEigenDouble) { run_suite<double>(); }
TEST(Svd3x3, MatchesEigenFloat) { run_suite<float>(); }

TEST(RankTwoCorrection, IsNearestRankTwoMatrix) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 100; ++trial) {
    double X[3][3], Xc[3][3];
    Eigen::Matrix3d A;
    for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = X[k / 3][k % 3] = n(rng);
    lmhls::rank2_correction(X, Xc);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d s = svd.singularValues();
    s(2) = 0;
    const Eigen::Matrix3d ref = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
    Eigen::Matrix3d got;
    for (int k = 0; k < 9; ++k) got(k / 3, k % 3) = Xc[k / 3][k % 3];
    EXPECT_LE((got - ref).norm(), 1e-13 * A.norm());
    EXPECT_LE(Eigen::JacobiSVD<Eigen::Matrix3d>(got).singularValues()(2), 1e-14 * A.norm());
  }
}

}  // namespace
