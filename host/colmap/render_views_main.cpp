// lmhls_render_views: N views of the rendered scene with their true cameras (see render_views.hpp).
//   lmhls_render_views IMAGE_DIR [--cameras DIR] [--views N] [--width PX] [--height PX] [--focal PX] [--arc M] [--seed N]
#include <CLI/CLI.hpp>

#include <iostream>

#include "host/colmap/render_views.hpp"
#include "host/common/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Render N views of a textured non-planar scene from known cameras (deterministic)"};
  std::string dir, cameras;
  lmhls::colmap::ViewsConfig c;
  app.add_option("image_dir", dir, "folder for the images (must exist)")->required();
  app.add_option("--cameras", cameras, "folder for the IMAGE.camera files (default: the image folder)");
  app.add_option("--views", c.views, "number of views")->capture_default_str();
  app.add_option("--width", c.width, "image width, pixels")->capture_default_str();
  app.add_option("--height", c.height, "image height, pixels")->capture_default_str();
  app.add_option("--focal", c.focal_px, "focal length, pixels")->capture_default_str();
  app.add_option("--arc", c.arc_width_m, "lateral spread of the camera centres, metres")->capture_default_str();
  app.add_option("--seed", c.texture_seed, "texture seed")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    lmhls::colmap::write_views(dir, cameras.empty() ? dir : cameras, c, lmhls::colmap::render_views(c));
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls_render_views: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
