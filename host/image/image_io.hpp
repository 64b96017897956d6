// Loading of the input images of `lmhls refine IMG1 IMG2`: grayscale, any format OpenCV decodes, with the
// bad-input checks (missing, corrupt, absurd header, too small) and the optional downscale.
#pragma once

#include <opencv2/core.hpp>

#include <mutex>
#include <cstddef>
#include <string>
#include <vector>

namespace lmhls::image {

// Images smaller than this on either side cannot hold the 8+ SIFT features the estimators need.
inline constexpr int kMinImageSide = 32;
// Refuse images whose header claims more pixels than this (a lying header must not trigger a huge allocation).
inline constexpr double kMaxImagePixels = 200e6;

// The image path's size policy: SIFT runs on the image downscaled so that its longer side is at most this
// (PairOptions::max_size, `--max-size`; keypoints are mapped back to the file's pixels). Why 2048 px.
// OpenCV's SIFT doubles the image before its first octave, so its work grows with 4x the pixel count, while
// the image path keeps the 8000 strongest keypoints per image whatever the size. What the F rests on is the
// matches among those, and the policy is the smallest size that keeps them. On the three pairs of the data
// above 2048 px (fountain-P11 3072, Kyoto 2592, wall 2272) the putative matches at 2048 px were 0.93-1.14 of
// full resolution's and at 1536 px 0.67-0.90; the error of F moved within its spread over sizes, in both
// directions; SIFT took 0.30-0.86 of its full-resolution time (docs/refine_images.md, "Image size";
// benchmarks/image/sift_octave_share). It is below COLMAP's 3200 px, whose SIFT runs on a GPU, and above the
// 1600 px hloc gives its SIFT. Images at or below it are untouched; 0 = full resolution.
inline constexpr int kDefaultMaxImageSide = 2048;

struct LoadedImage {
  cv::Mat gray;        // CV_8UC1, possibly downscaled
  int width = 0, height = 0;  // of the file, before downscaling
  double scale_x = 1.0, scale_y = 1.0;  // gray = file resized by these factors (<= 1; equal up to rounding)
};

// Loads `path` as 8-bit grayscale; if max_size > 0 and the longer side exceeds it, downscales (INTER_AREA) so
// the longer side is max_size. Throws UserError: kInputMissing (absent/unopenable), kInputMalformed (not
// an image OpenCV can decode, an absurd header, or a truncated or corrupt PNG/JPEG: check_image_bytes), kImageUnusable (smaller than kMinImageSide).
LoadedImage load_grayscale(const std::string& path, int max_size);

// The in-memory part of load_grayscale: `gray` (CV_8UC1, already decoded, e.g. a Python array) checked for
// kMinImageSide (kImageUnusable naming `name`) and downscaled as above. The result may share gray's pixels.
LoadedImage prepare_grayscale(const cv::Mat& gray, int max_size, const std::string& name);

// Largest image file read (a device or pipe named as an image must not exhaust memory).
inline constexpr std::size_t kMaxImageFileBytes = std::size_t(1) << 31;

// The whole content of the image file `path`. Throws UserError kInputMissing (absent, a directory,
// unreadable) or kInputMalformed (larger than kMaxImageFileBytes).
std::vector<unsigned char> read_image_bytes(const std::string& path);

// The checks load_grayscale makes on the file's bytes before decoding, in the same order: not empty, the
// PNG/JPEG header's size within kMaxImagePixels, and for PNG and JPEG a container that is whole (JPEG
// reaches its end-of-image marker; PNG chunks complete with valid CRCs up to IEND). Throws
// UserError(kInputMalformed) naming `path` and saying "truncated" or "corrupt". Other formats are left to
// the decoder.
void check_image_bytes(const std::vector<unsigned char>& bytes, const std::string& path);

// Image codecs (libpng, libjpeg) print their own complaints about a corrupt file straight to stderr; decoding
// runs with stderr silenced under this lock so the user sees only our one-line error. Anything else that
// writes to stderr while other threads may decode (the batch progress bar) takes the same lock.
std::mutex& stderr_lock();

// Maps a pixel coordinate of the downscaled image back to the file's pixels (pixel centres at integers).
inline double to_original(double coord, double scale) { return (coord + 0.5) / scale - 0.5; }

}  // namespace lmhls::image
