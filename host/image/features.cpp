#include "host/image/features.hpp"

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <set>
#include <mutex>

#include "host/common/errors.hpp"

namespace lmhls::image {
namespace {

// FLANN's randomised KD-trees draw from std::rand: seed it and build under one lock, so results do not
// depend on what other threads do.
std::mutex& flann_build_lock() {
  static std::mutex m;
  return m;
}

struct KnnResult {
  cv::Mat indices, dists;  // CV_32S / CV_32F, rows = queries, cols = k; dists are squared L2
};

KnnResult knn(const cv::Mat& train, const cv::Mat& query, int k, const MatchOptions& o) {
  std::unique_ptr<cv::flann::Index> index;
  {
    std::lock_guard<std::mutex> lock(flann_build_lock());
    std::srand(20240611U);
    index = std::make_unique<cv::flann::Index>(train, cv::flann::KDTreeIndexParams(o.trees), cvflann::FLANN_DIST_L2);
  }
  KnnResult r;
  index->knnSearch(query, r.indices, r.dists, k, cv::flann::SearchParams(o.checks));
  return r;
}

}  // namespace

Features detect_sift(const LoadedImage& image, int max_features, const std::string& path) {
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create(std::max(0, max_features));
  std::vector<cv::KeyPoint> keypoints;
  Features out;
  sift->detectAndCompute(image.gray, cv::noArray(), keypoints, out.descriptors);
  if (static_cast<int>(keypoints.size()) < kMinFeatures)
    fail(ExitCode::kImageUnusable, path + ": only " + std::to_string(keypoints.size()) +
                                       " SIFT features (featureless image; need at least " +
                                       std::to_string(kMinFeatures) + ")");
  out.points.reserve(keypoints.size());
  for (const auto& kp : keypoints)
    out.points.emplace_back(to_original(kp.pt.x, image.scale_x), to_original(kp.pt.y, image.scale_y));
  if (out.descriptors.type() != CV_32F) out.descriptors.convertTo(out.descriptors, CV_32F);
  return out;
}

PutativeMatches match_features(const Features& f1, const Features& f2, const MatchOptions& o) {
  PutativeMatches out;
  if (f1.descriptors.rows < 2 || f2.descriptors.rows < 2) return out;
  const KnnResult forward = knn(f2.descriptors, f1.descriptors, 2, o);
  KnnResult backward;
  if (o.mutual) backward = knn(f1.descriptors, f2.descriptors, 1, o);
  const double ratio2 = o.ratio * o.ratio;  // FLANN returns squared distances
  for (int i = 0; i < forward.indices.rows; ++i) {
    const int j = forward.indices.at<int>(i, 0);
    const float d0 = forward.dists.at<float>(i, 0), d1 = forward.dists.at<float>(i, 1);
    if (j < 0 || !(d0 < ratio2 * d1)) continue;
    if (o.mutual && backward.indices.at<int>(j, 0) != i) continue;
    const cv::Point2d& p = f1.points[i];
    const cv::Point2d& q = f2.points[j];
    out.matches.push_back({p.x, p.y, q.x, q.y});
    out.distances.push_back(std::sqrt(d0));
  }
  // SIFT repeats a keypoint once per dominant orientation; the copies match the same partner and would
  // count one correspondence several times in the estimators. Keep the first of each identical pair.
  std::set<std::array<double, 4>> seen;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < out.matches.size(); ++k) {
    const Match& m = out.matches[k];
    if (!seen.insert({m.x1, m.y1, m.x2, m.y2}).second) continue;
    out.matches[kept] = m;
    out.distances[kept] = out.distances[k];
    ++kept;
  }
  out.matches.resize(kept);
  out.distances.resize(kept);
  return out;
}

}  // namespace lmhls::image
