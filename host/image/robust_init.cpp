#include "host/image/robust_init.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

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
  if (name == "best") return InitMethod::kBest;
  fail(ExitCode::kUsage, "--init-method " + name + ": unknown (use ransac, lmeds, magsac, accurate or best)");
}

std::string init_method_name(InitMethod method) {
  switch (method) {
    case InitMethod::kRansac: return "ransac";
    case InitMethod::kLmeds: return "lmeds";
    case InitMethod::kMagsac: return "magsac";
    case InitMethod::kAccurate: return "accurate";
    case InitMethod::kBest: return "best";
  }
  return "?";
}

int opencv_flag(InitMethod method) {
  switch (method) {
    case InitMethod::kRansac: return cv::FM_RANSAC;
    case InitMethod::kLmeds: return cv::FM_LMEDS;
    case InitMethod::kMagsac: return cv::USAC_MAGSAC;
    case InitMethod::kAccurate: return cv::USAC_ACCURATE;
    case InitMethod::kBest: return cv::USAC_MAGSAC;
  }
  return cv::FM_RANSAC;
}

namespace {

// MAGSAC++ loss for a residual r with noise sigma uniform in (0, s], residuals of a 4-dimensional
// correspondence space (nu = 4, chi distribution), cut at k = 3.64 (its 0.99 quantile). Up to a constant factor:
//   rho(r) = s^2/2 gamma(3/2, r^2/(2 s^2)) + r^2/4 (Gamma(1/2, r^2/(2 s^2)) - Gamma(1/2, k^2/2)),  r < k s,
// constant beyond; gamma(3/2, x) = sqrt(pi)/2 erf(sqrt x) - sqrt(x) e^-x, Gamma(1/2, x) = sqrt(pi) erfc(sqrt x).
double magsac_loss(double r, double s) {
  const double k = 3.64;
  r = std::min(r, k * s);
  const double x = r * r / (2 * s * s);
  const double lower = 0.5 * std::sqrt(M_PI) * std::erf(std::sqrt(x)) - std::sqrt(x) * std::exp(-x);
  const double upper = std::sqrt(M_PI) * (std::erfc(std::sqrt(x)) - std::erfc(k / std::sqrt(2.0)));
  return s * s / 2 * lower + r * r / 4 * upper;
}

}  // namespace

double score_fundamental(const Eigen::Matrix3d& F, const std::vector<Match>& matches, double sigma_max_px) {
  double q = 0;
  for (double r : fundamental_residuals_px(F, matches, RfmResidual::kSampson))
    q += magsac_loss(std::isfinite(r) ? r : 1e30, sigma_max_px);
  return q;
}

namespace {
bool opencv_one(const std::vector<Match>& matches, InitMethod method, double threshold_px, double confidence,
                int max_iterations, unsigned seed, Eigen::Matrix3d& F, std::vector<char>* inlier_mask);
}  // namespace

bool opencv_fundamental(const std::vector<Match>& matches, InitMethod method, double threshold_px,
                        double confidence, int max_iterations, unsigned seed, Eigen::Matrix3d& F,
                        std::vector<char>* inlier_mask) {
  if (method != InitMethod::kBest)
    return opencv_one(matches, method, threshold_px, confidence, max_iterations, seed, F, inlier_mask);
  bool any = false;
  double best = INFINITY;
  for (InitMethod m : {InitMethod::kRansac, InitMethod::kLmeds, InitMethod::kMagsac, InitMethod::kAccurate}) {
    Eigen::Matrix3d G;
    std::vector<char> mask;
    if (!opencv_one(matches, m, threshold_px, confidence, max_iterations, seed, G, &mask)) continue;
    const double q = score_fundamental(G, matches, threshold_px);
    if (q < best) {
      best = q;
      any = true;
      F = G;
      if (inlier_mask) *inlier_mask = mask;
    }
  }
  return any;
}

namespace {
bool opencv_one(const std::vector<Match>& matches, InitMethod method, double threshold_px, double confidence,
                int max_iterations, unsigned seed, Eigen::Matrix3d& F, std::vector<char>* inlier_mask) {
  // The draw: FM_RANSAC / FM_LMEDS sample with the thread's RNG, reset from the seed. OpenCV's USAC methods
  // start a generator of their own from a fixed state, so their samples are fixed index sets; what a seed
  // changes there is which matches sit at those indices. A seed other than 0 therefore hands the matches
  // over in a seeded random order (and maps the mask back): another draw of the same estimator, as a
  // differently ordered match list would be. Seed 0 keeps the matches' own order.
  std::vector<std::size_t> order(matches.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  if (seed != 0) {
    std::mt19937_64 shuffle_rng(seed);
    std::shuffle(order.begin(), order.end(), shuffle_rng);
  }
  std::vector<Match> ordered(matches.size());
  for (std::size_t i = 0; i < order.size(); ++i) ordered[i] = matches[order[i]];
  std::vector<cv::Point2d> p1, p2;
  split(ordered, p1, p2);
  cv::theRNG().state = 0x9e3779b97f4a7c15ULL ^ seed;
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
    for (std::size_t i = 0; i < mask.size() && i < matches.size(); ++i) (*inlier_mask)[order[i]] = mask[i] ? 1 : 0;
  }
  return true;
}
}  // namespace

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
