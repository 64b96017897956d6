// Rendered image pairs for the tests, rendered once per build tree.
//
// render_pair() is deterministic: a pair is a function of its PairConfig and of the renderer's code. It is
// also slow under the sanitizers (a 400x300 pair takes about 15 s under ASan + UBSan against about 0.5 s at
// -O3), and ctest runs every case in a process of its own, so a process-wide cache would not help. The
// images are kept in the build tree instead, under render_cache/<key>/, where the key hashes every field
// of the config and the renderer's source file (a changed renderer renders afresh); the cameras and F are
// recomputed (pair_geometry). A first render writes to a private folder and renames it into place, so
// tests running in parallel never read a half-written pair.
#pragma once

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "host/image/render_scene.hpp"

namespace lmhls::test {

inline std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Every field of the config, exactly. A field added to PairConfig must be added here: the size check
// fails to compile until it is.
inline std::string config_key_text(const image::PairConfig& c) {
  static_assert(sizeof(image::PairConfig) == 104, "PairConfig changed: add the new field to config_key_text");
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %d %.17g %u %.17g",
                c.width, c.height, c.focal_px, c.baseline_m, c.baseline_dir.x(), c.baseline_dir.y(),
                c.baseline_dir.z(), c.yaw_deg, c.pitch_deg, c.roll_deg, int(c.planar_only), int(c.planar_with_box),
                c.texture_period_m, unsigned(c.texture_seed), c.noise_grey);
  return buf;
}

inline image::RenderedPair cached_render_pair(const image::PairConfig& c) {
  namespace fs = std::filesystem;
  std::ifstream src(std::string(LMHLS_SOURCE_DIR) + "/host/image/render_scene.cpp", std::ios::binary);
  std::stringstream code;
  code << src.rdbuf();
  char key[32];
  std::snprintf(key, sizeof key, "%016llx",
                static_cast<unsigned long long>(fnv1a(config_key_text(c), fnv1a(code.str()))));
  const fs::path dir = fs::path(LMHLS_BINARY_DIR) / "render_cache" / key;
  std::error_code ec;
  if (fs::exists(dir / "right.png", ec)) {
    image::RenderedPair pair = image::pair_geometry(c);
    pair.left = cv::imread((dir / "left.png").string(), cv::IMREAD_UNCHANGED);
    pair.right = cv::imread((dir / "right.png").string(), cv::IMREAD_UNCHANGED);
    if (!pair.left.empty() && !pair.right.empty()) return pair;
  }
  image::RenderedPair pair = image::render_pair(c);
  const fs::path temp = dir.string() + ".tmp." + std::to_string(::getpid());
  fs::create_directories(temp, ec);
  if (cv::imwrite((temp / "left.png").string(), pair.left) && cv::imwrite((temp / "right.png").string(), pair.right))
    fs::rename(temp, dir, ec);  // fails harmlessly when another process got there first
  fs::remove_all(temp, ec);
  return pair;
}

}  // namespace lmhls::test
