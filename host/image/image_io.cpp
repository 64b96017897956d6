#include "host/image/image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "host/common/errors.hpp"

namespace lmhls::image {
namespace {

// Width and height from a PNG or JPEG header, or {0, 0} when the format is another one (then OpenCV's own
// limit, CV_IO_MAX_IMAGE_PIXELS, applies). Only the header bytes are inspected.
std::pair<double, double> header_size(const std::vector<unsigned char>& b) {
  const auto be16 = [&](std::size_t i) { return double((b[i] << 8) | b[i + 1]); };
  const auto be32 = [&](std::size_t i) { return double((std::uint32_t(b[i]) << 24) | (b[i + 1] << 16) | (b[i + 2] << 8) | b[i + 3]); };
  if (b.size() >= 24 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return {be32(16), be32(20)};
  if (b.size() >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
    std::size_t i = 2;
    while (i + 9 < b.size()) {
      if (b[i] != 0xFF) return {0, 0};
      const unsigned marker = b[i + 1];
      if (marker == 0xFF) { ++i; continue; }
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) return {be16(i + 7), be16(i + 5)};
      if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7)) { i += 2; continue; }
      i += 2 + static_cast<std::size_t>(be16(i + 2));
    }
  }
  return {0, 0};
}

// Decodes with file descriptor 2 pointed at /dev/null for the duration (see stderr_lock()).
cv::Mat decode_quietly(const std::vector<unsigned char>& bytes) {
  std::lock_guard<std::mutex> guard(stderr_lock());
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
  cv::Mat gray;
  try {
    gray = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    gray.release();
  }
  std::fflush(stderr);
  if (saved >= 0 && null >= 0) ::dup2(saved, STDERR_FILENO);
  if (saved >= 0) ::close(saved);
  if (null >= 0) ::close(null);
  return gray;
}

}  // namespace

std::mutex& stderr_lock() {
  static std::mutex m;
  return m;
}

LoadedImage load_grayscale(const std::string& path, int max_size) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(ExitCode::kInputMissing, path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) fail(ExitCode::kInputMissing, path + ": is a directory, not an image");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ExitCode::kInputMissing, path + ": cannot open for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) fail(ExitCode::kInputMalformed, path + ": empty file, not an image");
  const auto [hw, hh] = header_size(bytes);
  if (hw * hh > kMaxImagePixels)
    fail(ExitCode::kInputMalformed, path + ": header claims " + std::to_string(long(hw)) + "x" +
                                        std::to_string(long(hh)) + " pixels, more than this tool accepts");
  cv::Mat gray = decode_quietly(bytes);
  if (gray.empty()) fail(ExitCode::kInputMalformed, path + ": not a readable image (corrupt or unsupported format)");
  if (gray.depth() != CV_8U) gray.convertTo(gray, CV_8U);
  return prepare_grayscale(gray, max_size, path);
}

LoadedImage prepare_grayscale(const cv::Mat& gray, int max_size, const std::string& path) {
  LoadedImage out;
  out.width = gray.cols;
  out.height = gray.rows;
  if (gray.cols < kMinImageSide || gray.rows < kMinImageSide)
    fail(ExitCode::kImageUnusable, path + ": image is too small (" + std::to_string(gray.cols) + "x" +
                                       std::to_string(gray.rows) + "; need at least " +
                                       std::to_string(kMinImageSide) + " pixels on each side)");
  const int longer = std::max(gray.cols, gray.rows);
  if (max_size > 0 && longer > max_size) {
    const double s = double(max_size) / longer;
    const cv::Size size(std::max(1, int(std::lround(gray.cols * s))), std::max(1, int(std::lround(gray.rows * s))));
    cv::resize(gray, out.gray, size, 0, 0, cv::INTER_AREA);
    out.scale_x = double(size.width) / gray.cols;
    out.scale_y = double(size.height) / gray.rows;
  } else {
    out.gray = gray;
  }
  return out;
}

}  // namespace lmhls::image
