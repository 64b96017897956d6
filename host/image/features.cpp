#include "host/image/features.hpp"

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <set>
#include <tuple>

#include "host/common/errors.hpp"

namespace lmhls::image {
namespace {

struct KnnResult {
  cv::Mat indices, dists;  // CV_32S / CV_32F, rows = queries, cols = k; dists are squared L2
};

KnnResult knn(const cv::Mat& train, const cv::Mat& query, int k, const MatchOptions& o) {
  // FLANN's randomised KD-trees draw from cv::theRNG(), which is per thread: reset it so the trees (and
  // hence the approximate neighbours) do not depend on what ran before in this thread.
  cv::theRNG().state = 0x2545F4914F6CDD1DULL;
  auto index = std::make_unique<cv::flann::Index>(train, cv::flann::KDTreeIndexParams(o.trees), cvflann::FLANN_DIST_L2);
  KnnResult r;
  index->knnSearch(query, r.indices, r.dists, k, cv::flann::SearchParams(o.checks));
  return r;
}

}  // namespace

Features detect_sift(const LoadedImage& image, int max_features, const std::string& path) {
  // cv::SIFT detects in parallel and its keypoint order (and, with a cap, which of equal responses survive)
  // depends on thread scheduling. Detect everything, then sort by a total order — response, then position,
  // size, angle — and keep the strongest `max_features`, so the output is the same on every run.
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create(0);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  sift->detectAndCompute(image.gray, cv::noArray(), keypoints, descriptors);
  std::vector<int> order(keypoints.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const cv::KeyPoint &p = keypoints[a], &q = keypoints[b];
    return std::tie(q.response, p.pt.y, p.pt.x, p.size, p.angle, p.octave) <
           std::tie(p.response, q.pt.y, q.pt.x, q.size, q.angle, q.octave);
  });
  if (max_features > 0 && static_cast<int>(order.size()) > max_features) order.resize(max_features);
  if (static_cast<int>(order.size()) < kMinFeatures)
    fail(ExitCode::kImageUnusable, path + ": only " + std::to_string(order.size()) +
                                       " SIFT features (featureless image; need at least " +
                                       std::to_string(kMinFeatures) + ")");
  Features out;
  out.points.reserve(order.size());
  out.descriptors.create(static_cast<int>(order.size()), descriptors.cols, CV_32F);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const cv::KeyPoint& kp = keypoints[order[k]];
    out.points.emplace_back(to_original(kp.pt.x, image.scale_x), to_original(kp.pt.y, image.scale_y));
    descriptors.row(order[k]).convertTo(out.descriptors.row(static_cast<int>(k)), CV_32F);
  }
  return out;
}

// RootSIFT: Euclidean distance between the square roots of L1-normalised descriptors is the Hellinger
// distance of the histograms, which weighs the many small bins more and the few dominant bins less than L2.
cv::Mat root_sift(const cv::Mat& d) {
  cv::Mat out(d.rows, d.cols, CV_32F);
  for (int r = 0; r < d.rows; ++r) {
    const double l1 = cv::norm(d.row(r), cv::NORM_L1);
    for (int c = 0; c < d.cols; ++c)
      out.at<float>(r, c) = l1 > 0 ? static_cast<float>(std::sqrt(std::max(0.0f, d.at<float>(r, c)) / l1)) : 0.0f;
  }
  return out;
}

PutativeMatches match_features(const Features& f1, const Features& f2, const MatchOptions& o) {
  PutativeMatches out;
  if (f1.descriptors.rows < 2 || f2.descriptors.rows < 2) return out;
  const cv::Mat d1 = o.root_sift ? root_sift(f1.descriptors) : f1.descriptors;
  const cv::Mat d2 = o.root_sift ? root_sift(f2.descriptors) : f2.descriptors;
  const KnnResult forward = knn(d2, d1, 2, o);
  KnnResult backward;
  if (o.mutual) backward = knn(d1, d2, 1, o);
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

PutativeMatches guided_matches(const Features& f1, const Features& f2, const Eigen::Matrix3d& F, double band_px,
                               const MatchOptions& o) {
  PutativeMatches out;
  if (f1.descriptors.rows < 1 || f2.descriptors.rows < 2) return out;
  const cv::Mat d1 = o.root_sift ? root_sift(f1.descriptors) : f1.descriptors;
  const cv::Mat d2 = o.root_sift ? root_sift(f2.descriptors) : f2.descriptors;
  const int n1 = d1.rows, n2 = d2.rows, dim = d1.cols;
  // Best partner so far of each keypoint of image 2: (squared distance, keypoint of image 1).
  std::vector<std::pair<float, int>> owner(static_cast<std::size_t>(n2), {std::numeric_limits<float>::infinity(), -1});
  std::vector<int> band;
  const double ratio2 = o.ratio * o.ratio;
  for (int i = 0; i < n1; ++i) {
    const cv::Point2d& p = f1.points[i];
    const Eigen::Vector3d l = F * Eigen::Vector3d(p.x, p.y, 1.0);
    const double norm = std::hypot(l.x(), l.y());
    if (!(norm > 0)) continue;
    const double reach = band_px * norm;
    band.clear();
    for (int j = 0; j < n2; ++j) {
      const cv::Point2d& q = f2.points[j];
      if (std::abs(l.x() * q.x + l.y() * q.y + l.z()) <= reach) band.push_back(j);
    }
    if (band.size() < 2) continue;  // no second candidate: the ratio test cannot be applied
    float best = std::numeric_limits<float>::infinity(), second = best;
    int best_j = -1;
    const float* a = d1.ptr<float>(i);
    for (int j : band) {
      const float* b = d2.ptr<float>(j);
      float dist = 0;
      for (int c = 0; c < dim; ++c) {
        const float diff = a[c] - b[c];
        dist += diff * diff;
      }
      if (dist < best) {
        second = best;
        best = dist;
        best_j = j;
      } else if (dist < second) {
        second = dist;
      }
    }
    if (best_j < 0 || !(best < ratio2 * second)) continue;
    if (best < owner[best_j].first) owner[best_j] = {best, i};
  }
  // One-to-one by location, best descriptor distance first: SIFT repeats a keypoint once per dominant
  // orientation, and each copy could otherwise bring its own partner for the same point.
  std::vector<std::pair<float, int>> order;
  for (int j = 0; j < n2; ++j)
    if (owner[j].second >= 0) order.push_back({owner[j].first, j});
  std::sort(order.begin(), order.end());
  std::set<std::pair<double, double>> used1, used2;
  for (const auto& [dist, j] : order) {
    const cv::Point2d& p = f1.points[owner[j].second];
    const cv::Point2d& q = f2.points[j];
    if (used1.count({p.x, p.y}) || used2.count({q.x, q.y})) continue;
    used1.insert({p.x, p.y});
    used2.insert({q.x, q.y});
    out.matches.push_back({p.x, p.y, q.x, q.y});
    out.distances.push_back(std::sqrt(dist));
  }
  return out;
}

}  // namespace lmhls::image
