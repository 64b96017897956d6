#include "host/colmap/render_views.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <iomanip>

#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"

namespace lmhls::colmap {

std::vector<image::PinholeCamera> view_cameras(const ViewsConfig& c) {
  if (c.views < 2 || c.views > 99) fail(ExitCode::kUsage, "--views " + std::to_string(c.views) + ": expected 2..99");
  if (c.width < 64 || c.height < 64 || c.width > 8192 || c.height > 8192)
    fail(ExitCode::kUsage, "image size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                               ": expected 64..8192 per side");
  std::vector<image::PinholeCamera> cams;
  // World frame = the scene's (x right, y down, z forward). Every camera looks at `target`.
  const Eigen::Vector3d target(0.2, 0.1, 6.5);
  for (int k = 0; k < c.views; ++k) {
    const double s = static_cast<double>(k) / (c.views - 1) - 0.5;  // -0.5 .. 0.5
    const Eigen::Vector3d C(c.arc_width_m * s, -0.15 + 0.3 * s * s, 0.6 * s * s);
    const Eigen::Vector3d z = (target - C).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d Q;  // camera-to-world: columns are the camera axes in the world
    Q << x, y, z;
    // A small roll per view (up to 3 degrees) so the views are not related by a pure translation pattern.
    const Eigen::Matrix3d roll = Eigen::AngleAxisd(3.0 * M_PI / 180 * std::sin(1.7 * k), Eigen::Vector3d::UnitZ())
                                     .toRotationMatrix();
    image::PinholeCamera cam;
    cam.K << c.focal_px, 0, (c.width - 1) / 2.0, 0, c.focal_px, (c.height - 1) / 2.0, 0, 0, 1;
    cam.R = (Q * roll).transpose();
    cam.t = -cam.R * C;
    cams.push_back(cam);
  }
  return cams;
}

std::vector<RenderedView> render_views(const ViewsConfig& c) {
  image::PairConfig scene;
  scene.width = c.width;
  scene.height = c.height;
  scene.focal_px = c.focal_px;
  scene.texture_seed = c.texture_seed;
  scene.noise_grey = c.noise_grey;
  std::vector<RenderedView> out;
  const std::vector<image::PinholeCamera> cams = view_cameras(c);
  for (int k = 0; k < c.views; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "view_%02d.png", k);
    out.push_back({name, cams[k], image::render_scene_view(scene, cams[k], static_cast<std::uint32_t>(k + 1))});
  }
  return out;
}

void write_views(const std::string& image_dir, const std::string& camera_dir, const ViewsConfig& c,
                 const std::vector<RenderedView>& views) {
  for (const RenderedView& v : views) {
    const std::string path = image_dir + "/" + v.name;
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".png", v.image, bytes)) fail(ExitCode::kOutputUnwritable, path + ": PNG encoding failed");
    write_file_atomically(path, [&](std::ostream& out) {
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    });
    write_file_atomically(camera_dir + "/" + v.name + ".camera", [&](std::ostream& out) {
      out << std::setprecision(17);
      const Eigen::Matrix3d Rt = v.camera.R.transpose();
      const Eigen::Vector3d C = v.camera.centre();
      for (int r = 0; r < 3; ++r) out << v.camera.K(r, 0) << " " << v.camera.K(r, 1) << " " << v.camera.K(r, 2) << "\n";
      out << "0 0 0\n";
      for (int r = 0; r < 3; ++r) out << Rt(r, 0) << " " << Rt(r, 1) << " " << Rt(r, 2) << "\n";
      out << C.x() << " " << C.y() << " " << C.z() << "\n" << c.width << " " << c.height << "\n";
    });
  }
}

}  // namespace lmhls::colmap
