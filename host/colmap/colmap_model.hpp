// COLMAP sparse models (the folder `colmap mapper` writes: cameras, images, points3D as .txt or .bin),
// reading, writing and reprojection in COLMAP's own camera models.
//
// Formats (COLMAP 3.8 src/base/reconstruction.cc; binary is little-endian):
//   cameras.bin   u64 n; per camera: u32 id, i32 model, u64 width, u64 height, f64 params[model's count]
//   images.bin    u64 n; per image: u32 id, f64 qw qx qy qz, f64 tx ty tz, u32 camera_id, name + '\0',
//                 u64 n2; per 2D point: f64 x, f64 y, u64 point3D_id (2^64 - 1: none)
//   points3D.bin  u64 n; per point: u64 id, f64 x y z, u8 r g b, f64 error, u64 n3; per element: u32 image_id,
//                 u32 point2D_idx
//   .txt          the same fields, one camera / point per line, an image on two lines (pose, then x y id ...),
//                 '#' comments.
// Pose: x_cam = R(q) X + t, q = (w, x, y, z) unit quaternion. Pixels: centre of the top-left pixel (0.5, 0.5).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lmhls::colmap {

// COLMAP model ids and names; params_count is -1 for unknown ids.
int camera_model_id(const std::string& name);  // -1 if unknown
std::string camera_model_name(int model);
int camera_params_count(int model);

struct ModelCamera {
  std::uint32_t id = 0;
  int model = 0;
  std::uint64_t width = 0, height = 0;
  std::vector<double> params;
};

struct ModelImage {
  std::uint32_t id = 0, camera_id = 0;
  Eigen::Vector4d qvec = Eigen::Vector4d(1, 0, 0, 0);  // w x y z
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
  std::string name;
  std::vector<Eigen::Vector2d> xy;
  std::vector<std::uint64_t> point3D_id;  // kNoPoint: no 3D point
  Eigen::Matrix3d R() const;
  Eigen::Vector3d centre() const { return -R().transpose() * tvec; }
};
constexpr std::uint64_t kNoPoint = ~std::uint64_t{0};

struct ModelPoint {
  std::uint64_t id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> rgb{{0, 0, 0}};
  double error = -1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> track;  // (image id, 2D point index)
};

struct Model {
  std::map<std::uint32_t, ModelCamera> cameras;
  std::map<std::uint32_t, ModelImage> images;
  std::map<std::uint64_t, ModelPoint> points;
  bool binary = true;  // the format it was read from
};

// Reads DIR/{cameras,images,points3D}.bin, or the .txt files when the .bin ones are absent. Validates
// everything (counts against the file size before allocating, parameter counts per model, track references);
// UserError (kInputMissing / kInputMalformed) naming the file otherwise.
Model read_model(const std::string& dir);

// Writes the model into `dir` (binary or text) as a whole: into a temporary sibling folder that is renamed
// to `dir` when complete. `dir` must not exist or be an empty folder; UserError(kOutputUnwritable) otherwise.
void write_model(const Model& model, const std::string& dir, bool binary);

// Projection in COLMAP's camera model (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, OPENCV_FISHEYE),
// written from COLMAP's formulas apart from the kernels' (hls/sba/opencv_camera.hpp). False if the
// model is another one or the point is behind the camera.
bool project(const ModelCamera& camera, const ModelImage& image, const Eigen::Vector3d& X, Eigen::Vector2d& xy);

// Sets every point's error to the mean reprojection error over its track (COLMAP's definition; an
// observation behind its camera counts sqrt(DBL_MAX), as COLMAP's) and returns the mean over all
// observations.
double update_point_errors(Model& model);
// Mean of the points' stored errors, as `colmap model_analyzer` reports it.
double mean_point_error(const Model& model);

Eigen::Matrix3d quaternion_to_matrix(const Eigen::Vector4d& qvec);
Eigen::Vector4d matrix_to_quaternion(const Eigen::Matrix3d& R);

}  // namespace lmhls::colmap
