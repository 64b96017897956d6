// Helpers of the image-path tests: a scratch folder per test, rendering pairs into it, and running the
// built lmhls binary (LMHLS_BINARY_DIR/host/lmhls) with its stdout, stderr and exit code captured.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "host/image/render_scene.hpp"
#include "testbench/common/render_cache.hpp"

namespace lmhls::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder under the system temp dir, removed when the test ends.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // A parameterised test's name holds a '/' ("Test/param"): flattened, or the folder would be nested and
    // its parent left behind.
    std::string name = info ? std::string(info->name()) : "x";
    for (char& ch : name)
      if (ch == '/') ch = '_';
    path_ = std::filesystem::temp_directory_path() / ("lmhls_image_" + tag + "_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  // Files in the folder (to check that nothing — no temporary either — was left behind).
  std::size_t file_count() const {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(path_)) n += e.is_regular_file() ? 1 : 0;
    return n;
  }

 private:
  std::filesystem::path path_;
};

inline CliRun run_lmhls(const std::string& args, const ScratchDir& dir) {
  const std::string out = dir / ".stdout", err = dir / ".stderr";
  const std::string cmd = std::string(LMHLS_BINARY_DIR) + "/host/lmhls " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Small views keep the tests fast; the scene and textures are those of the bundled sample pair.
inline image::PairConfig small_config() {
  image::PairConfig c;
  c.width = 400;
  c.height = 300;
  c.focal_px = 390;
  return c;
}

inline image::RenderedPair write_pair(const image::PairConfig& c, const std::string& left, const std::string& right) {
  image::RenderedPair p = cached_render_pair(c);
  EXPECT_TRUE(cv::imwrite(left, p.left));
  EXPECT_TRUE(cv::imwrite(right, p.right));
  return p;
}

}  // namespace lmhls::test
