#include "host/rfm/hartley_normalization.hpp"

#include <Eigen/LU>  // inverse()

#include <cmath>

#include "host/common/errors.hpp"

namespace lmhls {
namespace {

struct Similarity {
  double cx, cy, scale;
};

// Spread test: the 2x2 scatter matrix [a b; b c] of the points must have two non-negligible eigenvalues. A
// ratio below 1e-8 (a relative spread of 1e-4 across the line) means the points are on a line to within
// any realistic pixel accuracy. In closed form: the larger eigenvalue is m + r with m = (a + c) / 2 and
// r = hypot((a - c) / 2, b); the smaller is the determinant over it, (a c - b^2) / (m + r), which has no
// cancellation of m - r (its rounding is about 1e-16 of the larger, far below the 1e-8 threshold).
Similarity fit_similarity(const std::vector<Match>& m, bool second, const char* image) {
  const double n = static_cast<double>(m.size());
  double cx = 0, cy = 0;
  for (const Match& p : m) {
    cx += second ? p.x2 : p.x1;
    cy += second ? p.y2 : p.y1;
  }
  cx /= n;
  cy /= n;
  double sxx = 0, sxy = 0, syy = 0, mean_distance = 0;
  for (const Match& p : m) {
    const double dx = (second ? p.x2 : p.x1) - cx, dy = (second ? p.y2 : p.y1) - cy;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
    mean_distance += std::sqrt(dx * dx + dy * dy);  // pixel coordinates: no overflow; hypot was 12% of a refinement
  }
  mean_distance /= n;
  if (!(mean_distance > 1e-9))
    fail(ExitCode::kDegenerate, std::string("all points in ") + image + " coincide");
  const double larger = 0.5 * (sxx + syy) + std::hypot(0.5 * (sxx - syy), sxy);
  const double smaller = (sxx * syy - sxy * sxy) / larger;
  if (!(smaller > 1e-8 * larger))
    fail(ExitCode::kDegenerate, std::string("the points in ") + image + " are collinear: F is not determined");
  return {cx, cy, std::sqrt(2.0) / mean_distance};
}

Eigen::Matrix3d matrix_of(const Similarity& s) {
  Eigen::Matrix3d T;
  T << s.scale, 0, -s.scale * s.cx, 0, s.scale, -s.scale * s.cy, 0, 0, 1;
  return T;
}

}  // namespace

Normalization hartley_normalize(const std::vector<Match>& matches) {
  const Similarity s1 = fit_similarity(matches, false, "image 1");
  const Similarity s2 = fit_similarity(matches, true, "image 2");
  Normalization n;
  n.T1 = matrix_of(s1);
  n.T2 = matrix_of(s2);
  n.scale1 = s1.scale;
  n.scale2 = s2.scale;
  n.normalized.reserve(matches.size());
  for (const Match& p : matches)
    n.normalized.push_back({s1.scale * (p.x1 - s1.cx), s1.scale * (p.y1 - s1.cy), s2.scale * (p.x2 - s2.cx),
                            s2.scale * (p.y2 - s2.cy)});
  return n;
}

Eigen::Matrix3d denormalize_fundamental(const Eigen::Matrix3d& F_normalized, const Normalization& n) {
  return n.T2.transpose() * F_normalized * n.T1;
}

Eigen::Matrix3d normalize_fundamental(const Eigen::Matrix3d& F_pixels, const Normalization& n) {
  return n.T2.inverse().transpose() * F_pixels * n.T1.inverse();
}

}  // namespace lmhls
