// Stage-7 solvers (LDL^T and the seed's row reduction) against Eigen's LLT/LU on SPD systems.
// Tolerance: backward error |M y - b| <= c * eps * |M| |y| with c = 8 P (forward error then follows from
// the condition number, which the test keeps moderate).
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hls/linalg/ldlt_solve.hpp"
#include "hls/linalg/row_reduction_solve.hpp"

namespace {

template <class T, int P, bool kLdlt>
void check_random_spd() {
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  const double eps = std::numeric_limits<T>::epsilon();
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix<double, P, P> G;
    for (int k = 0; k < P * P; ++k) G(k / P, k % P) = n(rng);
    const Eigen::Matrix<double, P, P> M = G * G.transpose() + 0.1 * Eigen::Matrix<double, P, P>::Identity();
    Eigen::Matrix<double, P, 1> b;
    for (int k = 0; k < P; ++k) b(k) = n(rng);
    T m[P][P], rhs[P], y[P];
    for (int r = 0; r < P; ++r) {
      rhs[r] = T(b(r));
      for (int c = 0; c < P; ++c) m[r][c] = T(M(r, c));
    }
    const bool ok = kLdlt ? lmhls::ldlt_solve<T, P>(m, rhs, y) : lmhls::row_reduction_solve<T, P>(m, rhs, y);
    ASSERT_TRUE(ok);
    Eigen::Matrix<double, P, 1> got;
    for (int k = 0; k < P; ++k) got(k) = double(y[k]);
    const double backward = (M * got - b).norm() / (M.norm() * got.norm() + b.norm());
    EXPECT_LE(backward, 8 * P * eps);
  }
}

TEST(Solvers, LdltDouble) { check_random_spd<double, 8, true>(); }
TEST(Solvers, LdltFloat) { check_random_spd<float, 7, true>(); }
TEST(Solvers, RowReductionDouble) { check_random_spd<double, 8, false>(); }
TEST(Solvers, RowReductionFloat) { check_random_spd<float, 7, false>(); }

TEST(Solvers, SingularSystemsAreReported) {
  double M[3][3] = {{1, 2, 3}, {2, 4, 6}, {3, 6, 9}};  // rank 1
  double b[3] = {1, 2, 3}, y[3] = {-7, -7, -7};
  EXPECT_FALSE((lmhls::ldlt_solve<double, 3>(M, b, y)));
  EXPECT_FALSE((lmhls::row_reduction_solve<double, 3>(M, b, y)));
  EXPECT_EQ(y[0], -7);  // untouched on failure
  double Z[3][3] = {};
  EXPECT_FALSE((lmhls::ldlt_solve<double, 3>(Z, b, y)));
  EXPECT_FALSE((lmhls::row_reduction_solve<double, 3>(Z, b, y)));
  double N[3][3] = {{1, 0, 0}, {0, std::numeric_limits<double>::quiet_NaN(), 0}, {0, 0, 1}};
  EXPECT_FALSE((lmhls::ldlt_solve<double, 3>(N, b, y)));
  EXPECT_FALSE((lmhls::row_reduction_solve<double, 3>(N, b, y)));
}

TEST(Solvers, RowReductionPivotsWhereLdltNeedsNone) {
  // Symmetric indefinite with a zero leading entry: LDL^T (for SPD systems) must refuse it, row reduction
  // with partial pivoting solves it.
  double M[2][2] = {{0, 1}, {1, 0}}, b[2] = {2, 3}, y[2];
  EXPECT_FALSE((lmhls::ldlt_solve<double, 2>(M, b, y)));
  ASSERT_TRUE((lmhls::row_reduction_solve<double, 2>(M, b, y)));
  EXPECT_DOUBLE_EQ(y[0], 3);
  EXPECT_DOUBLE_EQ(y[1], 2);
}

}  // namespace
