// End-to-end time of one image pair: `lmhls refine A B` (load, SIFT on both images, matching, robust F,
// the LM core) against OpenCV's own pipeline on one thread (imread, SIFT 8000, FLANN kd-tree 5 trees /
// 50 checks, ratio 0.8, USAC_MAGSAC F at 1 px), the peer of the issue. The two run in turn, A B A B ...,
// in this process, so drift of the shared machine's speed affects both; the ratio is taken run by run and
// its median printed with the medians of each.
//
// With --truth, both pipelines' F is also scored against the calibrated pair's true F (Zhang's symmetric
// distance, host/image/pair_truth.hpp), so the time ratio comes with the accuracy each side reached in the
// same run; --max-size runs ours at that image size policy (PairOptions::max_size).
//
// Usage: bench_pair_vs_opencv IMAGE1 IMAGE2 [RUNS=5] [--truth CAMERA1 CAMERA2] [--max-size PX]
//        bench_pair_vs_opencv --opencv-once IMAGE1 IMAGE2   (the peer alone, once, as a process of its own: for
//        farm-bench against `lmhls refine IMAGE1 IMAGE2`, both started cold as a user starts them. In one
//        process the runs after the first reuse memory the allocator already holds, which a fresh process
//        does not have: scripts/bench_pair_time.sh)
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "host/common/errors.hpp"
#include "host/image/pair_truth.hpp"
#include "host/image/prefaulted_allocator.hpp"
#include "host/image/pair_pipeline.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct PeerResult {
  int inliers = 0;
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();  // zero when OpenCV found none
};

// OpenCV alone, one thread: its F and inlier count.
PeerResult opencv_pipeline(const std::string& a, const std::string& b) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const cv::Mat i1 = cv::imread(a, cv::IMREAD_GRAYSCALE), i2 = cv::imread(b, cv::IMREAD_GRAYSCALE);
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create(8000);
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  sift->detectAndCompute(i1, cv::noArray(), k1, d1);
  sift->detectAndCompute(i2, cv::noArray(), k2, d2);
  cv::FlannBasedMatcher matcher(cv::makePtr<cv::flann::KDTreeIndexParams>(5), cv::makePtr<cv::flann::SearchParams>(50));
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(d1, d2, knn, 2);
  std::vector<cv::Point2f> p1, p2;
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < 0.8f * m[1].distance) {
      p1.push_back(k1[m[0].queryIdx].pt);
      p2.push_back(k2[m[0].trainIdx].pt);
    }
  cv::Mat mask, F;
  if (p1.size() >= 8) F = cv::findFundamentalMat(p1, p2, cv::USAC_MAGSAC, 1.0, 0.999, mask);
  cv::setNumThreads(threads);
  PeerResult r;
  r.inliers = mask.empty() ? 0 : cv::countNonZero(mask);
  if (F.rows == 3 && F.cols == 3 && F.type() == CV_64F)
    for (int k = 0; k < 9; ++k) r.F(k / 3, k % 3) = F.at<double>(k / 3, k % 3);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--opencv-once") {
    std::printf("OpenCV SIFT+FLANN+MAGSAC, 1 thread: %d inliers\n", opencv_pipeline(argv[2], argv[3]).inliers);
    return 0;
  }
  std::vector<std::string> positional;
  std::optional<lmhls::image::PairTruth> truth;
  lmhls::image::PairOptions options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--truth" && i + 2 < argc) {
        truth = lmhls::image::calibrated_truth(lmhls::image::read_strecha_camera(argv[i + 1]),
                                               lmhls::image::read_strecha_camera(argv[i + 2]));
        i += 2;
      } else if (arg == "--max-size" && i + 1 < argc) {
        options.max_size = std::atoi(argv[++i]);
      } else {
        positional.push_back(arg);
      }
    }
  } catch (const lmhls::UserError& e) {
    std::fprintf(stderr, "bench_pair_vs_opencv: %s\n", e.what());
    return 2;
  }
  if (positional.size() < 2 || positional.size() > 3 || options.max_size < 0) {
    std::fprintf(stderr, "usage: %s IMAGE1 IMAGE2 [RUNS] [--truth CAMERA1 CAMERA2] [--max-size PX]\n", argv[0]);
    return 2;
  }
  const std::string a = positional[0], b = positional[1];
  const int runs = positional.size() > 2 ? std::max(1, std::atoi(positional[2].c_str())) : 5;
  // lmhls as the CLI runs it (SIFT's pyramids prefaulted, host/image/prefaulted_allocator.hpp) and, to
  // show what that allocator is worth, the same pipeline on OpenCV's own allocator.
  std::vector<double> ours, plain, peer, ratio, plain_ratio;
  int our_inliers = 0, plain_inliers = 0, peer_inliers = 0;
  Eigen::Matrix3d our_F, peer_F;
  const auto run_ours = [&](bool prefaulted) {
    std::optional<lmhls::image::ScopedPrefaultedAllocator> scope;
    if (prefaulted) scope.emplace();
    const lmhls::image::Estimate e = lmhls::image::run_pair(a, b, options).estimate;
    our_F = e.F;
    return e.inliers;
  };
  try {
    // One warm-up of each (page cache, OpenCV's thread pool), not counted.
    run_ours(true);
    opencv_pipeline(a, b);
    for (int r = 0; r < runs; ++r) {
      auto t = Clock::now();
      our_inliers = run_ours(true);
      ours.push_back(seconds_since(t));
      t = Clock::now();
      const PeerResult peer_result = opencv_pipeline(a, b);
      peer_inliers = peer_result.inliers;
      peer_F = peer_result.F;
      peer.push_back(seconds_since(t));
      t = Clock::now();
      plain_inliers = run_ours(false);
      plain.push_back(seconds_since(t));
      ratio.push_back(ours.back() / peer.back());
      plain_ratio.push_back(plain.back() / peer.back());
    }
  } catch (const lmhls::UserError& e) {
    std::fprintf(stderr, "bench_pair_vs_opencv: %s\n", e.what());
    return 1;
  }
  const auto line = [](const char* what, const std::vector<double>& v, const char* unit, int inliers) {
    std::printf("%-38s median %.3f%s (min %.3f, max %.3f)", what, median(v), unit,
                *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()));
    if (inliers >= 0) std::printf(", %d inliers", inliers);
    std::printf("\n");
  };
  std::printf("pair %s / %s, %d runs each, in turn; OpenCV threads for lmhls: %d; lmhls --max-size %d\n", a.c_str(),
              b.c_str(), runs, cv::getNumThreads(), options.max_size);
  line("lmhls refine (end to end, as the CLI)", ours, " s ", our_inliers);
  line("lmhls, OpenCV's default allocator", plain, " s ", plain_inliers);
  line("OpenCV SIFT+FLANN+MAGSAC, 1 thread", peer, " s ", peer_inliers);
  line("ratio lmhls / OpenCV (run by run)", ratio, "", -1);
  line("ratio, default allocator / OpenCV", plain_ratio, "", -1);
  if (truth) {
    // Both pipelines are deterministic (ours at its default draw, USAC_MAGSAC at OpenCV's fixed seed), so the
    // last run's F stands for every run.
    std::printf("F error against the true F (Zhang's symmetric distance, px): lmhls %.3f, OpenCV %.3f\n",
                lmhls::image::f_error_px(our_F, *truth),
                peer_F.isZero() ? INFINITY : lmhls::image::f_error_px(peer_F, *truth));
  }
  return 0;
}
