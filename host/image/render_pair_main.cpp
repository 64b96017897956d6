// lmhls_render_pair: writes a rendered two-view pair with its true geometry (see render_scene.hpp).
//   lmhls_render_pair OUT_DIR [--baseline M] [--yaw DEG] [--pitch DEG] [--roll DEG] [--seed N] [--planar]
// Files: left.png, right.png, F_true.txt (row-major, x2^T F x1 = 0), cameras.txt (K, R, t of both cameras,
// x ~ K (R X + t)), true_matches.txt (exact correspondences, x1 y1 x2 y2).
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include <iomanip>
#include <iostream>
#include <vector>

#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/image/render_scene.hpp"

namespace {

void write_matrix(std::ostream& out, const Eigen::Matrix3d& M) {
  out << std::setprecision(17);
  for (int r = 0; r < 3; ++r) out << M(r, 0) << " " << M(r, 1) << " " << M(r, 2) << "\n";
}

void write_png(const std::string& path, const cv::Mat& img) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", img, bytes)) lmhls::fail(lmhls::ExitCode::kOutputUnwritable, path + ": PNG encoding failed");
  lmhls::write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render a textured non-planar scene from two known cameras (deterministic)"};
  std::string dir;
  lmhls::image::PairConfig config;
  int seed = 1, matches = 200;
  app.add_option("out_dir", dir, "output directory (must exist)")->required();
  app.add_option("--baseline", config.baseline_m, "camera-2 baseline, metres")->capture_default_str();
  app.add_option("--yaw", config.yaw_deg, "camera-2 yaw, degrees")->capture_default_str();
  app.add_option("--pitch", config.pitch_deg, "camera-2 pitch, degrees")->capture_default_str();
  app.add_option("--roll", config.roll_deg, "camera-2 roll, degrees")->capture_default_str();
  app.add_option("--seed", seed, "texture seed")->capture_default_str();
  app.add_option("--true-matches", matches, "number of exact correspondences to write")->capture_default_str();
  app.add_flag("--planar", config.planar_only, "render a single plane (degenerate pair)");
  CLI11_PARSE(app, argc, argv);
  config.texture_seed = static_cast<std::uint32_t>(seed);
  try {
    const lmhls::image::RenderedPair pair = lmhls::image::render_pair(config);
    write_png(dir + "/left.png", pair.left);
    write_png(dir + "/right.png", pair.right);
    lmhls::write_file_atomically(dir + "/F_true.txt", [&](std::ostream& out) { write_matrix(out, pair.F_true); });
    lmhls::write_file_atomically(dir + "/cameras.txt", [&](std::ostream& out) {
      out << "# x ~ K (R X + t); world frame = camera 1. Per camera: K (3 lines), R (3 lines), t (1 line)\n";
      for (const auto* cam : {&pair.camera1, &pair.camera2}) {
        write_matrix(out, cam->K);
        write_matrix(out, cam->R);
        out << cam->t.x() << " " << cam->t.y() << " " << cam->t.z() << "\n";
      }
    });
    const std::vector<lmhls::Match> truth = lmhls::image::true_correspondences(config, pair, matches);
    lmhls::write_file_atomically(dir + "/true_matches.txt", [&](std::ostream& out) {
      out << "# exact correspondences of the rendered pair: x1 y1 x2 y2 (pixels)\n" << std::setprecision(10);
      for (const auto& m : truth) out << m.x1 << " " << m.y1 << " " << m.x2 << " " << m.y2 << "\n";
    });
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls_render_pair: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
