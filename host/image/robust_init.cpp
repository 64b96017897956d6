#include "host/image/robust_init.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>

#include "host/common/errors.hpp"

namespace lmhls::image {
namespace {

void split(const std::vector<Match>& matches, std::vector<cv::Point2d>& p1, std::vector<cv::Point2d>& p2) {
  p1.clear();
  p2.clear();
  for (const auto& m : matches) {
    p1.emplace_back(m.x1, m.y1);
    p2.emplace_back(m.x2, m.y2);
  }
}

// Standard deviations along the principal axes of a point set (larger first).
std::pair<double, double> principal_spread(const std::vector<Match>& matches, bool second) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& m : matches) mean += second ? Eigen::Vector2d(m.x2, m.y2) : Eigen::Vector2d(m.x1, m.y1);
  mean /= double(matches.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& m : matches) {
    const Eigen::Vector2d d = (second ? Eigen::Vector2d(m.x2, m.y2) : Eigen::Vector2d(m.x1, m.y1)) - mean;
    cov += d * d.transpose();
  }
  cov /= double(matches.size());
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues();  // ascending
  return {std::sqrt(std::max(ev(1), 0.0)), std::sqrt(std::max(ev(0), 0.0))};
}

}  // namespace

InitMethod parse_init_method(const std::string& name) {
  if (name == "ransac") return InitMethod::kRansac;
  if (name == "lmeds") return InitMethod::kLmeds;
  if (name == "magsac") return InitMethod::kMagsac;
  if (name == "accurate") return InitMethod::kAccurate;
  fail(ExitCode::kUsage, "--init-method " + name + ": unknown (use ransac, lmeds, magsac or accurate)");
}

std::string init_method_name(InitMethod method) {
  switch (method) {
    case InitMethod::kRansac: return "ransac";
    case InitMethod::kLmeds: return "lmeds";
    case InitMethod::kMagsac: return "magsac";
    case InitMethod::kAccurate: return "accurate";
  }
  return "?";
}

int opencv_flag(InitMethod method) {
  switch (method) {
    case InitMethod::kRansac: return cv::FM_RANSAC;
    case InitMethod::kLmeds: return cv::FM_LMEDS;
    case InitMethod::kMagsac: return cv::USAC_MAGSAC;
    case InitMethod::kAccurate: return cv::USAC_ACCURATE;
  }
  return cv::FM_RANSAC;
}

bool opencv_fundamental(const std::vector<Match>& matches, InitMethod method, double threshold_px,
                        double confidence, int max_iterations, unsigned seed, Eigen::Matrix3d& F,
                        std::vector<char>* inlier_mask) {
  std::vector<cv::Point2d> p1, p2;
  split(matches, p1, p2);
  cv::theRNG().state = 0x9e3779b97f4a7c15ULL ^ seed;  // FM_RANSAC / FM_LMEDS sample with the thread's RNG
  std::vector<uchar> mask;
  cv::Mat Fcv;
  try {
    Fcv = cv::findFundamentalMat(p1, p2, opencv_flag(method), threshold_px, confidence, max_iterations, mask);
  } catch (const cv::Exception&) {
    return false;
  }
  if (Fcv.rows != 3 || Fcv.cols != 3) return false;
  Eigen::Matrix3d M;
  cv::cv2eigen(Fcv, M);
  if (!M.allFinite() || M.norm() == 0) return false;
  F = canonical_fundamental(M);
  if (inlier_mask) {
    inlier_mask->assign(matches.size(), 0);
    for (std::size_t i = 0; i < mask.size() && i < matches.size(); ++i) (*inlier_mask)[i] = mask[i] ? 1 : 0;
  }
  return true;
}

RobustResult robust_fundamental(const std::vector<Match>& matches, const RobustOptions& o) {
  if (matches.size() < 8)
    fail(ExitCode::kTooFewData, "only " + std::to_string(matches.size()) + " putative matches (need at least 8)");
  RobustResult r;
  if (!opencv_fundamental(matches, o.method, o.threshold_px, o.confidence, o.max_iterations, o.seed, r.F, &r.inlier))
    fail(ExitCode::kDegenerate, init_method_name(o.method) + " found no fundamental matrix for " +
                                    std::to_string(matches.size()) + " matches (degenerate configuration)");
  for (char c : r.inlier) r.inliers += c ? 1 : 0;
  if (r.inliers < 8)
    fail(ExitCode::kTooFewData, "only " + std::to_string(r.inliers) + " of " + std::to_string(matches.size()) +
                                    " matches are inliers of the robust estimate (need at least 8)");
  return r;
}

void check_not_collinear(const std::vector<Match>& matches, const std::string& what) {
  for (int image = 0; image < 2; ++image) {
    const auto [major, minor] = principal_spread(matches, image == 1);
    // Thresholds: a band a few pixels tall leaves F's component across it undetermined; real inlier sets
    // spread over a good part of the image (minor/major ~ 0.3-0.7 on the pairs we tried).
    if (minor < 1.5 || minor < 0.03 * major)
      fail(ExitCode::kDegenerate, what + ": the points of image " + std::to_string(image + 1) +
                                      " lie on a line (spread " + std::to_string(minor) + " px across it)");
  }
}

double homography_fraction(const std::vector<Match>& matches, double threshold_px) {
  if (matches.size() < 4) return 1.0;
  std::vector<cv::Point2d> p1, p2;
  split(matches, p1, p2);
  cv::theRNG().state = 0x51ed270b27a3f1c5ULL;
  std::vector<uchar> mask;
  cv::Mat H;
  try {
    H = cv::findHomography(p1, p2, cv::RANSAC, threshold_px, mask, 5000, 0.999);
  } catch (const cv::Exception&) {
    return 0.0;
  }
  if (H.empty()) return 0.0;
  int n = 0;
  for (uchar m : mask) n += m ? 1 : 0;
  return double(n) / matches.size();
}

}  // namespace lmhls::image
