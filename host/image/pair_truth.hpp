// What is known to be true of an image pair, and how far an F is from it: the two kinds of ground truth the
// evaluation data carries (scripts/eval_pairs.sh, benchmarks/image/bench_pair_vs_opencv).
//
// - Annotated pairs (`<name>_pts.txt`, rows `x1 y1 1 x2 y2 1 flag`): the flag-1 rows are hand-picked true
//   correspondences. Error of an F: the RMS over them of the symmetric epipolar distance sqrt(d1^2 + d2^2)
//   (d1, d2 the point-to-epipolar-line distances in the two images; the core's f_i).
// - Calibrated pairs (Strecha's `.camera` files, strecha_camera.hpp): with the cameras K [R | t], the true F
//   of views a -> b is
//   F = K_b^-T [t_ab]x R_ab K_a^-1, R_ab = R_b R_a^T, t_ab = t_b - R_ab t_a. Error of an F: Zhang's
//   symmetric distance. Points are drawn uniformly in image 1 and their partners uniformly on the true
//   epipolar segment inside image 2; each pair scores the mean of its two point-to-line distances under F.
//   The same is done with the images swapped, and the error is the RMS over all points. It measures F over
//   the whole image, not only where the matches were, so an F that fits its inliers and bends elsewhere scores
//   badly.
#pragma once

#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

#include "host/image/strecha_camera.hpp"
#include "host/rfm/refine.hpp"

namespace lmhls {
namespace image {

struct PairTruth {
  std::vector<Match> annotated;           // flag-1 rows of an annotated pair
  std::optional<Eigen::Matrix3d> F_true;  // a calibrated pair
  int width1 = 0, height1 = 0, width2 = 0, height2 = 0;
};

// The flag-1 rows of a `_pts.txt` file (empty if there are none or the file cannot be read).
std::vector<Match> read_annotated_matches(const std::string& path);
// The truth of the calibrated pair a -> b (host/image/strecha_camera.hpp); throws UserError (kInputMalformed)
// when a camera has no image size.
PairTruth calibrated_truth(const StrechaCamera& a, const StrechaCamera& b);
// The error of F against the truth (annotated if F_true is empty), in pixels; the header says how.
double f_error_px(const Eigen::Matrix3d& F, const PairTruth& truth);

}  // namespace image
}  // namespace lmhls
