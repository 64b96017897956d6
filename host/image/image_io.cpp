#include "host/image/image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"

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

// Why the structure checks: OpenCV's imdecode returns whatever libjpeg/libpng produced when a file ends
// early (libjpeg pads a cut scan with grey and only warns; libpng stops at the last complete row), so a
// truncated download decodes "successfully" and fails much later as "too few matches". The checks below
// walk the container, which costs one pass over the bytes and no decoding:
//  - JPEG (ITU-T T.81, Annex B): SOI, then marker segments whose 2-byte length covers their payload; after
//    each SOS the entropy-coded data runs to the next marker that is not a stuffed 0xFF00 or a restart
//    marker RSTn; the file must reach EOI (0xFFD9). Bytes after EOI are allowed (cameras append data).
//  - PNG (ISO/IEC 15948): the 8-byte signature, then chunks of length, type, data and a CRC-32 over type and
//    data; the first chunk is IHDR, the last IEND. A chunk cut short is "truncated", a CRC that does not
//    match (a flipped byte anywhere in a chunk, IDAT included) is "corrupt".
// What they cannot see: a flipped byte inside JPEG entropy-coded data (JPEG has no checksum).

std::uint32_t be32_at(const std::vector<unsigned char>& b, std::size_t i) {
  return (std::uint32_t(b[i]) << 24) | (std::uint32_t(b[i + 1]) << 16) | (std::uint32_t(b[i + 2]) << 8) | b[i + 3];
}

// CRC-32 of PNG (ISO 3309 / ITU-T V.42, reflected polynomial 0xEDB88320), table-driven.
std::uint32_t crc32_of(const unsigned char* data, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t k = 0; k < 256; ++k) {
      std::uint32_t c = k;
      for (int bit = 0; bit < 8; ++bit) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[k] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Empty when the PNG container is whole, else why not ("truncated ..." or "corrupt ...").
std::string png_structure_problem(const std::vector<unsigned char>& b) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (b.size() < 8) return "truncated PNG (the file ends inside the signature)";
  if (!std::equal(kSignature, kSignature + 8, b.begin())) return "corrupt PNG (bad signature)";
  std::size_t i = 8;
  for (bool first = true;; first = false) {
    if (i + 8 > b.size()) return "truncated PNG (the file ends before the IEND chunk)";
    const std::uint32_t length = be32_at(b, i);
    const std::string type = printable(std::string(b.begin() + long(i) + 4, b.begin() + long(i) + 8));
    if (length > 0x7FFFFFFFu) return "corrupt PNG (chunk " + type + " claims " + std::to_string(length) + " bytes)";
    if (first && type != "IHDR") return "corrupt PNG (the first chunk is " + type + ", not IHDR)";
    if (b.size() < i + 12 || b.size() - i - 12 < length)
      return "truncated PNG (the file ends inside chunk " + type + ", before IEND)";
    if (crc32_of(&b[i + 4], 4 + std::size_t(length)) != be32_at(b, i + 8 + length))
      return "corrupt PNG (CRC mismatch in chunk " + type + " at byte " + std::to_string(i) + ")";
    if (type == "IEND") return "";
    i += 12 + std::size_t(length);
  }
}

// Empty when the JPEG marker structure reaches EOI, else why not.
std::string jpeg_structure_problem(const std::vector<unsigned char>& b) {
  const std::size_t n = b.size();
  const std::string cut = "truncated JPEG (the file ends ";
  bool frame = false, scan = false;
  std::size_t i = 2;  // after SOI
  for (;;) {
    if (i >= n) return cut + "before the end-of-image marker)";
    if (b[i] != 0xFF) return "corrupt JPEG (no marker at byte " + std::to_string(i) + ")";
    while (i < n && b[i] == 0xFF) ++i;  // fill bytes
    if (i >= n) return cut + "before the end-of-image marker)";
    const unsigned marker = b[i++];
    if (marker == 0xD9) {
      if (!frame || !scan) return "corrupt JPEG (end-of-image marker before any image data)";
      return "";
    }
    if (marker == 0x00 || marker == 0xD8) return "corrupt JPEG (invalid marker at byte " + std::to_string(i - 2) + ")";
    if ((marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) continue;  // RSTn, TEM: no length
    if (i + 2 > n) return cut + "inside a marker segment)";
    const std::size_t length = (std::size_t(b[i]) << 8) | b[i + 1];
    if (length < 2) return "corrupt JPEG (marker segment of length " + std::to_string(length) + ")";
    if (n - i < length) return cut + "inside a marker segment)";
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    frame = frame || sof;
    i += length;
    if (marker != 0xDA) continue;
    if (!frame) return "corrupt JPEG (scan before the frame header)";
    scan = true;
    // Entropy-coded data: up to the next 0xFF that starts a marker other than RSTn (0xFF00 is a stuffed 0xFF).
    for (;;) {
      const void* ff = i < n ? std::memchr(&b[i], 0xFF, n - i) : nullptr;
      if (!ff) return cut + "inside the image data, before the end-of-image marker)";
      i = std::size_t(static_cast<const unsigned char*>(ff) - b.data());
      if (i + 1 >= n) return cut + "inside the image data, before the end-of-image marker)";
      const unsigned next = b[i + 1];
      if (next == 0x00 || (next >= 0xD0 && next <= 0xD7)) {
        i += 2;
        continue;
      }
      if (next == 0xFF) {
        ++i;
        continue;
      }
      break;  // a marker: back to the segment loop
    }
  }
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

void check_image_bytes(const std::vector<unsigned char>& bytes, const std::string& path) {
  const std::string name = printable(path, 400);
  if (bytes.empty()) fail(ExitCode::kInputMalformed, name + ": empty file, not an image");
  // The pixel count first (a lying header is refused as such even where its CRC was not fixed up), then the
  // container.
  const auto [hw, hh] = header_size(bytes);
  if (hw * hh > kMaxImagePixels)
    fail(ExitCode::kInputMalformed, name + ": header claims " + std::to_string(long(hw)) + "x" +
                                        std::to_string(long(hh)) + " pixels, more than this tool accepts");
  std::string problem;
  if (bytes.size() >= 4 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G')
    problem = png_structure_problem(bytes);
  else if (bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8)
    problem = jpeg_structure_problem(bytes);
  if (!problem.empty()) fail(ExitCode::kInputMalformed, name + ": not a readable image: " + problem);
}

std::vector<unsigned char> read_image_bytes(const std::string& path) {
  check_input_path(path, "image");
  const std::string name = printable(path, 400);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ExitCode::kInputMissing, name + ": cannot open for reading");
  // Read in blocks up to the cap, so a device or a pipe named by mistake (/dev/zero) cannot exhaust memory.
  std::vector<unsigned char> bytes;
  char block[1 << 16];
  while (in) {
    in.read(block, std::streamsize(sizeof block));
    bytes.insert(bytes.end(), block, block + in.gcount());
    if (bytes.size() > kMaxImageFileBytes)
      fail(ExitCode::kInputMalformed, name + ": larger than " + std::to_string(kMaxImageFileBytes >> 20) +
                                          " MiB, more than this tool accepts as an image file");
  }
  if (in.bad()) fail(ExitCode::kInputMissing, name + ": read error");
  return bytes;
}

LoadedImage load_grayscale(const std::string& path, int max_size) {
  const std::vector<unsigned char> bytes = read_image_bytes(path);
  check_image_bytes(bytes, path);
  cv::Mat gray = decode_quietly(bytes);
  if (gray.empty())
    fail(ExitCode::kInputMalformed, printable(path, 400) + ": not a readable image (corrupt or unsupported format)");
  if (gray.depth() != CV_8U) gray.convertTo(gray, CV_8U);
  return prepare_grayscale(gray, max_size, path);
}

LoadedImage prepare_grayscale(const cv::Mat& gray, int max_size, const std::string& path) {
  LoadedImage out;
  out.width = gray.cols;
  out.height = gray.rows;
  if (gray.cols < kMinImageSide || gray.rows < kMinImageSide)
    fail(ExitCode::kImageUnusable, printable(path, 400) + ": image is too small (" + std::to_string(gray.cols) + "x" +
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
