// N views of the rendered scene of host/image/render_scene.hpp with known cameras, for the COLMAP pipeline
// tests and scripts/bench_colmap.sh. The cameras stand on a shallow arc in front of the scene and all look at
// one point inside it (between the box and the back wall), so every view overlaps every other and the
// triangulation angle between the outer views is about 20 degrees.
//
// Files written by write_views: view_00.png ... (8-bit grey) into one folder and, per image, IMAGE.camera
// into another (COLMAP's feature extractor reads every file of its image folder), in the format of
// Strecha et al.'s calibrated scenes (../shared/data/README.md): K (3 lines), a line of zeros, the
// camera-to-world rotation R^T (3 lines), the centre C (1 line), width and height. Pixel convention of K:
// the centre of the top-left pixel is (0, 0) (COLMAP's is (0.5, 0.5); poses do not depend on it).
#pragma once

#include <string>
#include <vector>

#include "host/image/render_scene.hpp"

namespace lmhls::colmap {

struct ViewsConfig {
  int views = 6;
  int width = 640, height = 480;
  double focal_px = 560;
  double arc_width_m = 2.4;   // lateral spread of the camera centres, metres
  unsigned texture_seed = 1;
  double noise_grey = 1.0;
};

struct RenderedView {
  std::string name;  // view_00.png, ...
  image::PinholeCamera camera;
  cv::Mat image;
};

// The cameras only (cheap); render_views also renders the images.
std::vector<image::PinholeCamera> view_cameras(const ViewsConfig& config);
std::vector<RenderedView> render_views(const ViewsConfig& config);

// Writes the PNGs into `image_dir` and the .camera files into `camera_dir` (both must exist), atomically.
void write_views(const std::string& image_dir, const std::string& camera_dir, const ViewsConfig& config,
                 const std::vector<RenderedView>& views);

}  // namespace lmhls::colmap
