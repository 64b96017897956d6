// SIFT features and putative matches for `lmhls refine IMG1 IMG2`: cv::SIFT keypoints (strongest `max_features`),
// FLANN KD-tree k = 2 nearest neighbours, Lowe's ratio test and an optional mutual (cross) check.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "host/image/image_io.hpp"
#include "host/rfm/refine.hpp"

namespace lmhls::image {

// Fewer keypoints than this in an image and no fundamental matrix can be estimated (8-point minimum).
inline constexpr int kMinFeatures = 8;

struct Features {
  std::vector<cv::Point2d> points;  // keypoint centres in pixels of the ORIGINAL file (downscale undone)
  cv::Mat descriptors;              // CV_32F, one SIFT descriptor per row
};

struct MatchOptions {
  double ratio = 0.8;   // Lowe's ratio: best distance < ratio * second best
  bool mutual = false;  // keep i -> j only if j's nearest neighbour in image 1 is i
  int checks = 64;      // FLANN leaves visited per query (accuracy / speed of the approximate search)
  int trees = 4;        // randomised KD-trees in the FLANN index
  bool root_sift = false;  // RootSIFT (Arandjelovic & Zisserman 2012): L1-normalise, square root, then L2
};

// Detects SIFT on `image` (at most max_features, strongest first; 0 = no cap). Throws
// UserError(kImageUnusable) naming `path` when fewer than kMinFeatures are found.
Features detect_sift(const LoadedImage& image, int max_features, const std::string& path);

struct PutativeMatches {
  std::vector<Match> matches;    // pixels of the original files
  std::vector<float> distances;  // descriptor distance of each match
};

// kNN matching 1 -> 2 with the ratio test (and 2 -> 1 for the mutual check). Deterministic: the randomised
// index is built from a freshly seeded per-thread RNG.
PutativeMatches match_features(const Features& f1, const Features& f2, const MatchOptions& options);

// Guided matching (Hartley & Zisserman, sec. 11.6 "guided matching"): once F is known, the partner of a
// keypoint x of image 1 lies within `band_px` of its epipolar line F x in image 2. Searching only that band,
// the ratio test compares the nearest descriptor with the second nearest *among geometrically possible
// partners*, so a true match that lost to a look-alike elsewhere in the image (repeated texture, a similar
// corner) is recovered, and one whose nearest neighbour is off the line is never proposed. The result is
// one-to-one by location (best descriptor distance first), so no point of either image is used twice.
// Cost: one point-line distance per keypoint pair and one descriptor distance per keypoint pair within the
// band (39 ms for 4583 x 4183 keypoints of the 6 MP fountain pair). Same descriptor space as match_features.
PutativeMatches guided_matches(const Features& f1, const Features& f2, const Eigen::Matrix3d& F, double band_px,
                               const MatchOptions& options);

}  // namespace lmhls::image
