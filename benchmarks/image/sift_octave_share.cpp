// Where SIFT's keypoints come from as an image grows: for one image at several sizes (its longer side
// downscaled with INTER_AREA, as the image path's size policy does), OpenCV's SIFT without a cap, one
// thread: the keypoints found, the share of them in the doubled first octave (OpenCV upsamples the image
// 2x before its first octave, which holds 3/4 of the pyramid's pixels), and the detection time. The
// figures beside kDefaultMaxImageSide (host/image/image_io.hpp): the doubled octave's share differs by image
// (9 % of the keypoints on fountain-P11, 85 % on Kyoto), so the policy rests on the matches, not on it.
//
// Usage: sift_octave_share IMAGE [SIDE ...]   (default sides: full, 2560, 2048, 1536, 1280, 1024, 768)
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IMAGE [SIDE ...]\n", argv[0]);
    return 2;
  }
  const cv::Mat image = cv::imread(argv[1], cv::IMREAD_GRAYSCALE);
  if (image.empty()) {
    std::fprintf(stderr, "sift_octave_share: %s: not a readable image\n", argv[1]);
    return 4;
  }
  const int full = std::max(image.cols, image.rows);
  std::vector<int> sides;
  for (int i = 2; i < argc; ++i) sides.push_back(std::atoi(argv[i]));
  if (sides.empty()) sides = {full, 2560, 2048, 1536, 1280, 1024, 768};
  cv::setNumThreads(1);
  std::printf("%-6s %-11s %10s %16s %10s\n", "side", "size", "keypoints", "doubled octave", "detect ms");
  for (int side : sides) {
    if (side <= 0 || side > full) continue;
    cv::Mat scaled = image;
    if (side < full) {
      const double s = double(side) / full;
      cv::resize(image, scaled, cv::Size(), s, s, cv::INTER_AREA);
    }
    std::vector<cv::KeyPoint> keypoints;
    const auto t = std::chrono::steady_clock::now();
    cv::SIFT::create(0)->detect(scaled, keypoints);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    // OpenCV packs the octave into the low byte of KeyPoint::octave; -1 (the doubled image) reads as 255.
    const long doubled = std::count_if(keypoints.begin(), keypoints.end(),
                                       [](const cv::KeyPoint& k) { return (k.octave & 255) == 255; });
    std::printf("%-6d %5dx%-5d %10zu %15.1f%% %10.0f\n", side, scaled.cols, scaled.rows, keypoints.size(),
                keypoints.empty() ? 0.0 : 100.0 * doubled / keypoints.size(), ms);
  }
  return 0;
}
