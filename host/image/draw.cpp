#include "host/image/draw.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/image/pair_pipeline.hpp"

namespace lmhls::image {
namespace {

// Draws the line a x + b y + c = 0 (original pixels of an image) on the panel at x offset `dx`, scaled.
void draw_line(cv::Mat& canvas, const Eigen::Vector3d& l, const LoadedImage& img, int dx, const cv::Scalar& colour) {
  const double W = img.width - 1, H = img.height - 1;
  cv::Point2d p, q;
  if (std::abs(l.y()) > std::abs(l.x())) {
    p = {0, -l.z() / l.y()};
    q = {W, -(l.z() + l.x() * W) / l.y()};
  } else {
    p = {-l.z() / l.x(), 0};
    q = {-(l.z() + l.y() * H) / l.x(), H};
  }
  cv::Point a(cvRound(p.x * img.scale_x) + dx, cvRound(p.y * img.scale_y));
  cv::Point b(cvRound(q.x * img.scale_x) + dx, cvRound(q.y * img.scale_y));
  if (cv::clipLine(cv::Rect(dx, 0, img.gray.cols, img.gray.rows), a, b))
    cv::line(canvas, a, b, colour, 1, cv::LINE_AA);
}

cv::Point at(double x, double y, const LoadedImage& img, int dx) {
  return {cvRound(x * img.scale_x) + dx, cvRound(y * img.scale_y)};
}

}  // namespace

cv::Mat epipolar_picture(const PairResult& r, int lines) {
  const int w1 = r.left.gray.cols, w2 = r.right.gray.cols;
  const int h = std::max(r.left.gray.rows, r.right.gray.rows);
  cv::Mat canvas(h, w1 + w2, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::cvtColor(r.left.gray, canvas(cv::Rect(0, 0, w1, r.left.gray.rows)), cv::COLOR_GRAY2BGR);
  cv::cvtColor(r.right.gray, canvas(cv::Rect(w1, 0, w2, r.right.gray.rows)), cv::COLOR_GRAY2BGR);
  std::vector<std::size_t> inliers;
  for (std::size_t i = 0; i < r.matches.size(); ++i)
    if (r.estimate.inlier[i]) inliers.push_back(i);
  const cv::Scalar green(60, 220, 60);
  for (std::size_t i : inliers) {
    const Match& m = r.matches[i];
    cv::circle(canvas, at(m.x1, m.y1, r.left, 0), 2, green, 1, cv::LINE_AA);
    cv::circle(canvas, at(m.x2, m.y2, r.right, w1), 2, green, 1, cv::LINE_AA);
  }
  // The sample: greedy farthest-point selection over the inliers' image-1 positions (starting from the
  // strongest), so the lines cover the picture instead of crowding where features are densest.
  const int n = std::min<int>(lines, static_cast<int>(inliers.size()));
  std::vector<std::size_t> sample;
  std::vector<double> gap(inliers.size(), std::numeric_limits<double>::infinity());
  for (std::size_t pick = 0; static_cast<int>(sample.size()) < n;) {
    sample.push_back(inliers[pick]);
    const Match& p = r.matches[inliers[pick]];
    std::size_t far = 0;
    for (std::size_t i = 0; i < inliers.size(); ++i) {
      const Match& q = r.matches[inliers[i]];
      gap[i] = std::min(gap[i], std::hypot(q.x1 - p.x1, q.y1 - p.y1));
      if (gap[i] > gap[far]) far = i;
    }
    pick = far;
  }
  for (int k = 0; k < n; ++k) {
    const Match& m = r.matches[sample[k]];
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(180 * k / std::max(1, n), 255, 255)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    const cv::Scalar colour(c[0], c[1], c[2]);
    const Eigen::Vector3d x1(m.x1, m.y1, 1), x2(m.x2, m.y2, 1);
    draw_line(canvas, r.estimate.F * x1, r.right, w1, colour);
    draw_line(canvas, r.estimate.F.transpose() * x2, r.left, 0, colour);
    cv::circle(canvas, at(m.x1, m.y1, r.left, 0), 5, colour, 2, cv::LINE_AA);
    cv::circle(canvas, at(m.x2, m.y2, r.right, w1), 5, colour, 2, cv::LINE_AA);
  }
  return canvas;
}

void write_epipolar_picture(const std::string& path, const PairResult& r, int lines) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) ext = ".png";
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, epipolar_picture(r, lines), bytes);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) fail(ExitCode::kOutputUnwritable, path + ": cannot encode a picture with extension " + ext);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace lmhls::image
