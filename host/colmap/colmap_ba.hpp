// `lmhls ba --colmap-model DIR [--out DIR2]`: bundle adjustment of a COLMAP sparse model with the SBA kernels
// (host/ba/bundle_adjuster.hpp), in one of the kernels' camera models (host/ba/bal_problem.hpp, CameraModel):
//
//   COLMAP: x_cam = R X + t, (u, v) = x_cam.xy / x_cam.z, pixel = (fx (u + du) + cx, fy (v + dv) + cy), image
//           y down; (du, dv) the model's distortion (SIMPLE_RADIAL, RADIAL: radial; OPENCV: radial and
//           tangential; OPENCV_FISHEYE: of the angle).
//   BAL:    P = R_b X + t_b, p = -P.xy / P.z, x = f (1 + k1 |p|^2 + k2 |p|^4) p, origin at the centre, y up.
//           With D = diag(1, -1, -1): R_b = D R, t_b = D t gives p = (u, -v), so the BAL observation of
//           pixel (x, y) is (x - cx, -(y - cy)) and f = fx: COLMAP's SIMPLE_PINHOLE, SIMPLE_RADIAL and
//           RADIAL exactly, with the principal point held (COLMAP's default), and the shipped tops take it.
//   OpenCV: hls/sba/opencv_camera.hpp, COLMAP's own projection (fx, fy, cx, cy, four distortion terms) on
//           the stored pixels. Every other case: PINHOLE and OPENCV, OPENCV_FISHEYE, or the principal point
//           refined. A model with one focal length (SIMPLE_*, RADIAL) puts it at fx and fy, one free
//           parameter in two places; the terms a model lacks are held at 0. Fisheye cameras beside others are
//           refused (one camera model per problem).
// The intrinsics of a COLMAP camera are one set of free parameters shared by all its images
// (host/ba/free_parameters.hpp); the refine options hold the focal length, the principal point or the extra
// parameters as COLMAP's do. The written model has the input's cameras, ids and models; only their values
// change.
// Images without an observation and points are written unchanged where the adjuster does not touch them;
// every point's error is recomputed (COLMAP's bundle_adjuster leaves the stored errors as they were).
// Stopping: COLMAP's bundle_adjuster runs with zero tolerances up to its iteration limit; for COLMAP models
// lmhls stops at a relative cost change or step below 1e-12 (not the BAL path's 1e-6), see colmap_ba.cpp.
#pragma once

#include <string>

#include "host/ba/bal_problem.hpp"
#include "host/ba/ba_settings.hpp"
#include "host/ba/free_parameters.hpp"
#include "host/colmap/colmap_model.hpp"

namespace lmhls::colmap {

// What is refined besides the points, as COLMAP's BundleAdjustmentOptions (refine_focal_length,
// refine_principal_point, refine_extra_params, refine_extrinsics) with COLMAP's defaults. Refining the
// principal point adjusts the model in the OpenCV camera model (header).
struct ColmapRefine {
  bool focal_length = true, principal_point = false, extra_params = true, extrinsics = true;
};

struct ColmapBaArgs {
  std::string model, problem, out;
  ba::BaSettings settings;  // the options of `lmhls ba`, all of them
  bool json = false, quiet = false;
  ColmapRefine refine;
};

// The BAL problem of a model and what is needed to map it back.
struct BalMapping {
  ba::BalProblem problem;
  std::vector<std::uint32_t> image_of_camera;  // BAL camera -> image id
  std::vector<std::uint64_t> point_of_index;   // BAL point -> point id
  // What the adjuster moves: each image's pose; the intrinsics once per COLMAP camera, shared by its
  // images; the terms the model lacks held at 0.
  ba::FreeParameters free;
};
BalMapping model_to_bal(const Model& model, const std::string& dir, const ColmapRefine& refine = ColmapRefine());
// The model with the parameters of `refined` (same layout as mapping.problem): the same cameras with
// their refined values, point errors recomputed.
Model bal_to_model(const Model& model, const BalMapping& mapping, const ba::BalProblem& refined);

int run_colmap_ba(const ColmapBaArgs& args);

}  // namespace lmhls::colmap
