// RFM residuals (hls/rfm/rfm_residual.hpp) against an Eigen reference written from the definitions:
// symmetric epipolar distance = sqrt(d1^2 + d2^2), d1 the distance of m1 to the line F^T m2 in image 1,
// d2 that of m2 to F m1 in image 2; Sampson = |m2^T F m1| / |grad|. Double tolerance 1e-12 relative: a
// few dozen flops, each with rounding eps.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

#include "hls/rfm/rfm_residual.hpp"

namespace {

double point_line_distance(const Eigen::Vector3d& line, const Eigen::Vector3d& point) {
  return std::abs(line.dot(point)) / line.head<2>().norm();
}

TEST(RfmResidual, SymmetricAndSampsonMatchDefinitions) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 500; ++trial) {
    double F[3][3];
    Eigen::Matrix3d Fe;
    for (int k = 0; k < 9; ++k) Fe(k / 3, k % 3) = F[k / 3][k % 3] = n(rng);
    const Eigen::Vector3d m1(n(rng), n(rng), 1), m2(n(rng), n(rng), 1);
    const double w1 = 0.5 + std::abs(n(rng)), w2 = 0.5 + std::abs(n(rng));
    const auto t = lmhls::epipolar_terms(F, m1(0), m1(1), m2(0), m2(1));
    // Weighted distances: image k distances scaled by sqrt(w_k).
    const double d1 = point_line_distance(Fe.transpose() * m2, m1), d2 = point_line_distance(Fe * m1, m2);
    const double symmetric = std::sqrt(w1 * d1 * d1 + w2 * d2 * d2);
    const double r = m2.dot(Fe * m1);
    const Eigen::Vector3d l1 = Fe.transpose() * m2, l2 = Fe * m1;
    const double sampson = std::abs(r) / std::sqrt(l1.head<2>().squaredNorm() / w1 + l2.head<2>().squaredNorm() / w2);
    const double fs = lmhls::epipolar_residual(lmhls::RfmResidual::kSymmetric, t, w1, w2);
    const double fp = lmhls::epipolar_residual(lmhls::RfmResidual::kSampson, t, w1, w2);
    EXPECT_NEAR(std::abs(fs), symmetric, 1e-12 * (1 + symmetric));
    EXPECT_NEAR(std::abs(fp), sampson, 1e-12 * (1 + sampson));
    EXPECT_EQ(fs >= 0, r >= 0);  // sign of r kept (see rfm_residual.hpp)
  }
}

}  // namespace
