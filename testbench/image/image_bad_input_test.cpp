// Every bad-input class of `lmhls refine IMG1 IMG2`: missing file, corrupt image, too small and
// featureless images, fewer than 8 matches, degenerate configurations (one plane; points on one line),
// an unwritable output path, identical images. Each must exit with its own code and one stderr line that
// names the input and the cause, print nothing on stdout and leave no output (or temporary) file behind.
#include <opencv2/imgproc.hpp>

#include "host/common/errors.hpp"
#include "image_test_util.hpp"

namespace lmhls::test {
namespace {

// Runs `lmhls refine <args> --out DIR/F.txt --draw DIR/pic.png` and checks the failure contract.
void expect_failure(const ScratchDir& dir, const std::string& args, ExitCode code,
                    const std::vector<std::string>& message_parts) {
  const std::size_t files_before = dir.file_count();
  const CliRun run = run_lmhls("refine " + args + " --out " + (dir / "F.txt") + " --draw " + (dir / "pic.png"), dir);
  EXPECT_EQ(run.code, static_cast<int>(code)) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  // One line: "lmhls: <message>\n".
  EXPECT_EQ(run.err.rfind("lmhls: ", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  for (const std::string& part : message_parts) EXPECT_NE(run.err.find(part), std::string::npos) << part << " | " << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "F.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pic.png"));
  EXPECT_EQ(dir.file_count(), files_before) << "a temporary or partial file was left behind";
}

class ImageBadInput : public ::testing::Test {
 protected:
  void SetUp() override { pair_ = write_pair(small_config(), dir_ / "l.png", dir_ / "r.png"); }
  ScratchDir dir_{"bad"};
  image::RenderedPair pair_;
};

TEST_F(ImageBadInput, MissingFile) {
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "absent.png"), ExitCode::kInputMissing,
                 {dir_ / "absent.png", "no such file"});
}

TEST_F(ImageBadInput, CorruptImage) {
  // A real PNG cut off after 40 % of its bytes, and a text file with an image extension.
  std::vector<unsigned char> png;
  cv::imencode(".png", pair_.left, png);
  std::ofstream(dir_ / "corrupt.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size() * 2 / 5);
  expect_failure(dir_, (dir_ / "corrupt.png") + " " + (dir_ / "r.png"), ExitCode::kInputMalformed,
                 {dir_ / "corrupt.png", "not a readable image"});
  std::ofstream(dir_ / "text.jpg") << "not a picture\n";
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "text.jpg"), ExitCode::kInputMalformed,
                 {dir_ / "text.jpg", "not a readable image"});
}

TEST_F(ImageBadInput, LyingHeader) {
  // A PNG whose header claims 100000 x 100000 pixels: refused before any decoder allocates for it.
  std::vector<unsigned char> png;
  cv::imencode(".png", pair_.left, png);
  for (int k = 0; k < 2; ++k) {  // IHDR width at bytes 16..19, height at 20..23 (big endian)
    png[16 + 4 * k] = 0x00;
    png[17 + 4 * k] = 0x01;
    png[18 + 4 * k] = 0x86;
    png[19 + 4 * k] = 0xA0;
  }
  std::ofstream(dir_ / "huge.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size());
  expect_failure(dir_, (dir_ / "huge.png") + " " + (dir_ / "r.png"), ExitCode::kInputMalformed,
                 {dir_ / "huge.png", "100000x100000"});
}

TEST_F(ImageBadInput, LyingJpegHeader) {
  // A JPEG whose SOF0 frame header claims 60000 x 60000 pixels.
  std::vector<unsigned char> jpg;
  cv::imencode(".jpg", pair_.left, jpg);
  std::size_t sof = 2;
  while (sof + 9 < jpg.size() && !(jpg[sof] == 0xFF && jpg[sof + 1] == 0xC0)) ++sof;
  ASSERT_LT(sof + 9, jpg.size());
  for (std::size_t k : {sof + 5, sof + 7}) {  // height, then width (big endian)
    jpg[k] = 0xEA;
    jpg[k + 1] = 0x60;
  }
  std::ofstream(dir_ / "huge.jpg", std::ios::binary).write(reinterpret_cast<const char*>(jpg.data()), jpg.size());
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "huge.jpg"), ExitCode::kInputMalformed,
                 {dir_ / "huge.jpg", "60000x60000"});
}

TEST_F(ImageBadInput, TooSmallImage) {
  cv::imwrite(dir_ / "tiny.png", pair_.left(cv::Rect(0, 0, 20, 20)));
  expect_failure(dir_, (dir_ / "tiny.png") + " " + (dir_ / "r.png"), ExitCode::kImageUnusable,
                 {dir_ / "tiny.png", "too small"});
}

TEST_F(ImageBadInput, FeaturelessImage) {
  cv::imwrite(dir_ / "flat.png", cv::Mat(300, 400, CV_8UC1, cv::Scalar(128)));
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "flat.png"), ExitCode::kImageUnusable,
                 {dir_ / "flat.png", "featureless"});
}

TEST_F(ImageBadInput, FewerThanEightMatches) {
  // Only the 10 strongest SIFT features per view: most are not seen in both, so fewer than 8 match.
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "r.png") + " --features 10", ExitCode::kTooFewData,
                 {dir_ / "l.png", "matches", "need at least 8"});
}

TEST_F(ImageBadInput, DrawsOutsideTheirRangeAreAUsageError) {
  // --draws K runs the robust estimator K times: 0 would run nothing, and past 100 a typo (--draws 1000)
  // would cost minutes; both are refused before any image is read.
  for (const char* k : {"0", "101", "-3"})
    expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "r.png") + " --draws " + k, ExitCode::kUsage,
                   {"--draws", "must be in [1, 100]"});
}

// A planar scene is not an input error any more: it is reported with its homography (image_scenes_test.cpp).

TEST_F(ImageBadInput, PointsOnOneLine) {
  // A rectified pair (pure sideways motion: rows correspond) of which only a 10-pixel band keeps its
  // texture: every match lies (nearly) on one line.
  image::PairConfig c = small_config();
  c.baseline_dir = Eigen::Vector3d(1, 0, 0);
  c.yaw_deg = c.pitch_deg = c.roll_deg = 0;
  const image::RenderedPair p = cached_render_pair(c);
  cv::Mat l(p.left.size(), CV_8UC1, cv::Scalar(128)), r = l.clone();
  p.left.rowRange(145, 155).copyTo(l.rowRange(145, 155));
  p.right.rowRange(145, 155).copyTo(r.rowRange(145, 155));
  cv::imwrite(dir_ / "bl.png", l);
  cv::imwrite(dir_ / "br.png", r);
  expect_failure(dir_, (dir_ / "bl.png") + " " + (dir_ / "br.png"), ExitCode::kDegenerate, {dir_ / "bl.png", "line"});
}

TEST_F(ImageBadInput, UnwritableOutput) {
  const std::size_t files_before = dir_.file_count();
  const CliRun run = run_lmhls("refine " + (dir_ / "l.png") + " " + (dir_ / "r.png") + " --out " +
                                   (dir_ / "no_such_dir/F.txt"),
                               dir_);
  EXPECT_EQ(run.code, static_cast<int>(ExitCode::kOutputUnwritable)) << run.err;
  EXPECT_NE(run.err.find(dir_ / "no_such_dir/F.txt"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.out.empty());
  EXPECT_EQ(dir_.file_count(), files_before);
  // A directory given as the picture path.
  const CliRun run2 = run_lmhls("refine " + (dir_ / "l.png") + " " + (dir_ / "r.png") + " --draw " + dir_.path().string(), dir_);
  EXPECT_EQ(run2.code, static_cast<int>(ExitCode::kOutputUnwritable)) << run2.err;
  EXPECT_NE(run2.err.find("is a directory"), std::string::npos) << run2.err;
}

TEST_F(ImageBadInput, IdenticalImages) {
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "l.png"), ExitCode::kIdenticalInputs, {dir_ / "l.png", "identical"});
  // The same picture under another name (and re-encoded as JPEG at high quality: not bit-identical, but
  // nothing moved).
  cv::imwrite(dir_ / "same.jpg", pair_.left, {cv::IMWRITE_JPEG_QUALITY, 98});
  expect_failure(dir_, (dir_ / "l.png") + " " + (dir_ / "same.jpg"), ExitCode::kIdenticalInputs,
                 {dir_ / "same.jpg", "same view"});
}

}  // namespace
}  // namespace lmhls::test
