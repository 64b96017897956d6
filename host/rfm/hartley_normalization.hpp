// Hartley's normalisation (Hartley 1997, "In defense of the eight-point algorithm"): per image, move the
// centroid to the origin and scale so the mean distance from it is sqrt(2).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "host/rfm/refine.hpp"

namespace lmhls {

struct Normalization {
  Eigen::Matrix3d T1, T2;   // normalised = T_k * pixel (homogeneous)
  double scale1, scale2;    // the isotropic scale factor of T_k
  std::vector<Match> normalized;
};

// Throws UserError(kDegenerate) if the points of either image are coincident or (near) collinear.
Normalization hartley_normalize(const std::vector<Match>& matches);

// F in pixels from F in normalised coordinates: F_pix = T2^T F_n T1 (and the inverse map).
Eigen::Matrix3d denormalize_fundamental(const Eigen::Matrix3d& F_normalized, const Normalization& n);
Eigen::Matrix3d normalize_fundamental(const Eigen::Matrix3d& F_pixels, const Normalization& n);

}  // namespace lmhls
