// Truncated and corrupt images are refused as such (exit 4, "truncated" / "corrupt" in the one-line
// message) instead of being decoded partially: OpenCV's imdecode returns the rows libjpeg/libpng managed
// to produce, so a cut download would otherwise run on and fail as "too few matches" (exit 5).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "host/common/errors.hpp"
#include "host/image/image_io.hpp"
#include "host/image/render_scene.hpp"
#include "testbench/common/render_cache.hpp"
#include "testbench/reliability/cli_run.hpp"

namespace lmhls::test {
namespace {

using Bytes = std::vector<unsigned char>;

// Small: the container checks do not care about the size, and the CLI case fails before matching.
image::RenderedPair small_pair() {
  image::PairConfig c;
  c.width = 160;
  c.height = 120;
  c.focal_px = 160;
  return cached_render_pair(c);
}

Bytes encode(const cv::Mat& m, const std::string& ext, std::vector<int> params = {}) {
  Bytes b;
  EXPECT_TRUE(cv::imencode(ext, m, b, params));
  return b;
}

// The message of check_image_bytes, or "" if it accepts the bytes.
std::string problem_of(const Bytes& b) {
  try {
    image::check_image_bytes(b, "img");
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInputMalformed) << e.what();
    return e.what();
  }
  return "";
}

Bytes prefix(const Bytes& b, std::size_t n) { return Bytes(b.begin(), b.begin() + long(n)); }

std::vector<std::size_t> cut_points(std::size_t size) {
  // From 4 bytes on the file is recognisable as PNG / JPEG; shorter stubs are left to the decoder.
  std::vector<std::size_t> cuts = {4, 5, 8, 20, size / 10, size * 3 / 10, size / 2, size * 9 / 10, size - 2, size - 1};
  cuts.erase(std::remove_if(cuts.begin(), cuts.end(), [&](std::size_t c) { return c == 0 || c >= size; }), cuts.end());
  return cuts;
}

class ImageIntegrity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { pair_ = new image::RenderedPair(small_pair()); }
  static void TearDownTestSuite() { delete pair_; }
  static image::RenderedPair* pair_;
};
image::RenderedPair* ImageIntegrity::pair_ = nullptr;

TEST_F(ImageIntegrity, WholeFilesPass) {
  EXPECT_EQ(problem_of(encode(pair_->left, ".png")), "");
  EXPECT_EQ(problem_of(encode(pair_->left, ".jpg")), "");
  EXPECT_EQ(problem_of(encode(pair_->left, ".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1})), "") << "progressive";
  EXPECT_EQ(problem_of(encode(pair_->left, ".jpg", {cv::IMWRITE_JPEG_RST_INTERVAL, 4})), "") << "restart markers";
  // Bytes after the end (cameras append data after EOI; tools after IEND) are allowed.
  Bytes jpg = encode(pair_->left, ".jpg"), png = encode(pair_->left, ".png");
  jpg.insert(jpg.end(), {'t', 'r', 'a', 'i', 'l'});
  png.insert(png.end(), {0, 1, 2});
  EXPECT_EQ(problem_of(jpg), "");
  EXPECT_EQ(problem_of(png), "");
  // Formats without a container check go to the decoder unchanged.
  EXPECT_EQ(problem_of(encode(pair_->left, ".bmp")), "");
}

TEST_F(ImageIntegrity, TruncatedJpegRefused) {
  for (const auto& params : std::vector<std::vector<int>>{{}, {cv::IMWRITE_JPEG_PROGRESSIVE, 1},
                                                          {cv::IMWRITE_JPEG_RST_INTERVAL, 4}}) {
    const Bytes jpg = encode(pair_->left, ".jpg", params);
    for (std::size_t cut : cut_points(jpg.size())) {
      const std::string msg = problem_of(prefix(jpg, cut));
      EXPECT_NE(msg.find("truncated JPEG"), std::string::npos) << "cut at " << cut << "/" << jpg.size() << ": " << msg;
    }
  }
}

TEST_F(ImageIntegrity, TruncatedPngRefused) {
  const Bytes png = encode(pair_->left, ".png");
  for (std::size_t cut : cut_points(png.size())) {
    const std::string msg = problem_of(prefix(png, cut));
    EXPECT_NE(msg.find("truncated PNG"), std::string::npos) << "cut at " << cut << "/" << png.size() << ": " << msg;
  }
}

TEST_F(ImageIntegrity, CorruptPngAndJpegRefused) {
  const Bytes png = encode(pair_->left, ".png");
  // One flipped bit anywhere after the signature fails the chunk's CRC (or its length / type fields).
  for (std::size_t at : {std::size_t(12), std::size_t(20), png.size() / 2, png.size() - 20}) {
    Bytes bad = png;
    bad[at] ^= 0x10;
    const std::string msg = problem_of(bad);
    // (A flip in IHDR's width or height can also make the header claim an absurd size, refused as such.)
    EXPECT_TRUE(msg.find("corrupt PNG") != std::string::npos || msg.find("truncated PNG") != std::string::npos ||
                msg.find("header claims") != std::string::npos)
        << "flip at " << at << ": " << msg;
  }
  Bytes bad = png;
  bad[png.size() / 2] ^= 0x01;  // inside IDAT: only the CRC can tell
  EXPECT_NE(problem_of(bad).find("CRC mismatch in chunk IDAT"), std::string::npos) << problem_of(bad);
  bad = png;
  bad[1] = 'Q';
  EXPECT_EQ(problem_of(bad), "") << "not a PNG signature any more: left to the decoder";

  const Bytes jpg = encode(pair_->left, ".jpg");
  Bytes broken = jpg;
  broken[2] = 0x12;  // the marker after SOI
  EXPECT_NE(problem_of(broken).find("corrupt JPEG"), std::string::npos) << problem_of(broken);
  // EOI straight after SOI: no frame, no scan.
  EXPECT_NE(problem_of(Bytes{0xFF, 0xD8, 0xFF, 0xD9}).find("corrupt JPEG"), std::string::npos);
}

// A truncated image end to end: the CLI says "truncated" and exits 4 (rather than decoding the cut file,
// finding too few SIFT matches and exiting 5).
TEST_F(ImageIntegrity, CliRefusesCutFiles) {
  TempDir dir("image_integrity");
  const std::string left = dir / "left.png";
  cv::imwrite(left, pair_->left);
  for (const char* ext : {".jpg", ".png"}) {
    const Bytes whole = encode(pair_->right, ext);
    const std::string cut = dir / (std::string("right_cut") + ext);
    write_text(cut, std::string(whole.begin(), whole.begin() + long(whole.size() * 4 / 10)));
    const CliResult r = run_cli("refine " + left + " " + cut + " --json", dir);
    EXPECT_EQ(r.code, 4) << ext << ": " << r.err;
    EXPECT_NE(r.err.find(cut + ": not a readable image: truncated"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  Bytes png = encode(pair_->right, ".png");
  png[png.size() / 2] ^= 0x40;
  const std::string corrupt = dir / "right_corrupt.png";
  write_text(corrupt, std::string(png.begin(), png.end()));
  const CliResult r = run_cli("refine " + left + " " + corrupt, dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find(corrupt + ": not a readable image: corrupt PNG"), std::string::npos) << r.err;
  // A directory given as an image.
  const CliResult d = run_cli("refine " + left + " " + dir.str(), dir);
  EXPECT_EQ(d.code, 3) << d.err;
  EXPECT_NE(d.err.find(dir.str() + ": is a directory"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace lmhls::test
