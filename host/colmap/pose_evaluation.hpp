// Camera poses of a reconstruction against known cameras (Strecha's .camera files, or the renderer's).
//
// The reconstruction is defined up to a similarity X_true = s R_a X + t_a. R_a is taken from the
// orientations (the rotation that brings the estimated camera rotations closest to the true ones in the
// Frobenius norm: an SVD), then s and t_a from the centres by linear least squares. Aligning the rotation by
// the centres alone (Umeyama) is ill-conditioned when the centres are nearly collinear, as along a street
// or an arc of views; orientations fix it for any number >= 2 of images. Then per image:
//   position error = |s R_a (C_est - mean C_est) + mean C_true - C_true| (units of the truth: metres for
//   the Strecha scenes), rotation error = angle of R_true (R_est R_a^T)^T.
// Independently of the alignment, per pair of registered images (i, j): the relative rotation error
// angle((R_j R_i^T)_true^T (R_j R_i^T)_est) and the angle between the true and estimated directions of
// C_j - C_i, seen from camera i. These are the only measures for a two-image reconstruction.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <string>

#include "host/colmap/colmap_model.hpp"
#include "host/image/strecha_camera.hpp"

namespace lmhls::colmap {

// A known camera: Strecha's format, read by host/image/strecha_camera.hpp.
using TrueCamera = image::StrechaCamera;
using image::read_strecha_camera;

// DIR/NAME.camera for every image of `model` that has one; images without a file are left out.
std::map<std::uint32_t, TrueCamera> read_strecha_cameras(const std::string& dir, const Model& model);

struct PoseErrors {
  int registered = 0, with_truth = 0;
  bool aligned = false;  // at least 2 images with truth: similarity alignment done
  double scale = 0;      // of the alignment (truth units per model unit)
  double position_mean = 0, position_median = 0, position_max = 0;
  double rotation_mean_deg = 0, rotation_median_deg = 0, rotation_max_deg = 0;
  double relative_rotation_mean_deg = 0, relative_rotation_max_deg = 0;
  double relative_direction_mean_deg = 0, relative_direction_max_deg = 0;
  double truth_extent = 0;  // largest distance between two true centres (scale of the position errors)
};

PoseErrors evaluate_poses(const Model& model, const std::map<std::uint32_t, TrueCamera>& truth);
nlohmann::json pose_errors_json(const PoseErrors& errors);

}  // namespace lmhls::colmap
