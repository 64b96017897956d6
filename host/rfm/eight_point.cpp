// Normalised eight-point algorithm (Hartley 1997; Hartley & Zisserman, Alg. 11.1): each match gives one
// row (x2 x1, x2 y1, x2, y2 x1, y2 y1, y2, x1, y1, 1) of A f = 0 in normalised coordinates; f is the right
// singular vector of A with the smallest singular value, then rank 2 is enforced by zeroing sigma_3.
#include <Eigen/Dense>

#include "host/common/errors.hpp"
#include "host/rfm/hartley_normalization.hpp"
#include "host/rfm/refine.hpp"

namespace lmhls {

Eigen::Matrix3d eight_point_fundamental(const std::vector<Match>& matches) {
  if (matches.size() < 8)
    fail(ExitCode::kTooFewData, "the 8-point estimate needs at least 8 matches, got " + std::to_string(matches.size()));
  const Normalization norm = hartley_normalize(matches);
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  for (const Match& p : norm.normalized) {
    Eigen::Matrix<double, 9, 1> row;
    row << p.x2 * p.x1, p.x2 * p.y1, p.x2, p.y2 * p.x1, p.y2 * p.y1, p.y2, p.x1, p.y1, 1.0;
    AtA += row * row.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA);
  const Eigen::Matrix<double, 9, 1> ev = eig.eigenvalues();  // ascending; singular values squared
  // Two (near) null directions: the matches admit a family of F (e.g. all points on one plane, or only
  // 7 distinct matches). 1e-12 on squared singular values is 1e-6 relative in singular value.
  if (!(ev(1) > 1e-12 * ev(8)))
    fail(ExitCode::kDegenerate,
         "the matches do not determine F (a one-parameter family fits them: planar scene or repeated matches)");
  const Eigen::Matrix<double, 9, 1> f = eig.eigenvectors().col(0);
  Eigen::Matrix3d F;
  F << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = svd.singularValues();
  s(2) = 0;
  F = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  return canonical_fundamental(denormalize_fundamental(F, norm));
}

}  // namespace lmhls
