// Robust initial fundamental matrix for the image path of `lmhls refine`: one of OpenCV's RANSAC/USAC family
// on the putative matches, plus the degeneracy checks that no estimator can repair (collinear points, a
// single plane, no motion).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "host/rfm/refine.hpp"

namespace lmhls::image {

// kBest: all four, keeping the F with the best MAGSAC++ score on all matches (score_fundamental).
enum class InitMethod { kRansac, kLmeds, kMagsac, kAccurate, kBest };

InitMethod parse_init_method(const std::string& name);  // ransac | lmeds | magsac | accurate | best
std::string init_method_name(InitMethod method);
int opencv_flag(InitMethod method);  // cv::FM_RANSAC, cv::FM_LMEDS, cv::USAC_MAGSAC, cv::USAC_ACCURATE

struct RobustOptions {
  InitMethod method = InitMethod::kMagsac;
  double threshold_px = 1.0;  // inlier threshold handed to OpenCV (for MAGSAC++: the maximum noise scale)
  double confidence = 0.9999;
  int max_iterations = 20000;
  // The estimator's draw (robust_init.cpp, opencv_one): 0 = the matches' own order and OpenCV's fixed
  // generator state, the default; any other value is another draw of the same estimator.
  unsigned seed = 0;
};

struct RobustResult {
  Eigen::Matrix3d F;          // x2^T F x1 = 0, canonical
  std::vector<char> inlier;   // per putative match, as OpenCV marked it
  int inliers = 0;
};

// Runs the estimator. Throws UserError(kDegenerate) if it returns no model, kTooFewData if fewer than 8
// matches are given or fewer than 8 inliers result.
RobustResult robust_fundamental(const std::vector<Match>& matches, const RobustOptions& options);

// Same estimator, any method, without the inlier-count policy (for the accuracy comparison tool).
// Returns false if OpenCV returns no model.
bool opencv_fundamental(const std::vector<Match>& matches, InitMethod method, double threshold_px,
                        double confidence, int max_iterations, unsigned seed, Eigen::Matrix3d& F,
                        std::vector<char>* inlier_mask);

// MAGSAC++'s marginalised loss (Barath et al., CVPR 2020) summed over all matches, on the Sampson distance,
// for noise scales uniform in (0, sigma_max]: lower is better; needs no inlier threshold beyond sigma_max.
double score_fundamental(const Eigen::Matrix3d& F, const std::vector<Match>& matches, double sigma_max_px);

// Throws UserError(kDegenerate) naming `what` if the points of either image are (nearly) collinear: the
// smaller principal spread (standard deviation) is under 1.5 px or under 3 % of the larger.
void check_not_collinear(const std::vector<Match>& matches, const std::string& what);

// Fraction of `matches` explained by one homography fitted robustly (RANSAC at threshold_px): close to 1
// when all matches lie on one plane (or the camera only rotated), where F is not determined.
double homography_fraction(const std::vector<Match>& matches, double threshold_px);

}  // namespace lmhls::image
