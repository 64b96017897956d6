// `lmhls ba --colmap-model DIR [--out DIR2]`: bundle adjustment of a COLMAP sparse model with the SBA kernels
// (host/ba/bundle_adjuster.hpp), through the BAL camera model of the kernels. Mapping (docs/colmap.md):
//
//   COLMAP: x_cam = R X + t, (u, v) = x_cam.xy / x_cam.z, pixel = (fx (u + du) + cx, fy (v + dv) + cy),
//           (du, dv) = (u, v) (k1 r^2 + k2 r^4), image y down.
//   BAL:    P = R_b X + t_b, p = -P.xy / P.z, x = f (1 + k1 |p|^2 + k2 |p|^4) p, origin at the centre, y up.
//   With D = diag(1, -1, -1): R_b = D R, t_b = D t gives p = (u, -v), so the BAL observation of pixel (x, y)
//   is (x - cx, -(y - cy) fx / fy) and f = fx. The principal point is subtracted and therefore held fixed (as
//   COLMAP's bundle adjuster does by default). PINHOLE with fx != fy: the aspect fy / fx is held fixed and
//   the y residual is measured in units of fx (weight (fx / fy)^2 relative to COLMAP's cost).
//   The kernels always adjust f, k1 and k2 of every image, so the written camera is the COLMAP model that
//   holds them exactly: SIMPLE_PINHOLE, SIMPLE_RADIAL, RADIAL -> RADIAL; PINHOLE -> OPENCV with p1 = p2 = 0.
//   BAL has one camera per image: a COLMAP camera shared by several images is split, the image with the
//   smallest id keeps the camera id and the others get new ids after the largest one.
// Images without an observation and points are written unchanged where the adjuster does not touch them;
// every point's error is recomputed (COLMAP's bundle_adjuster leaves the stored errors as they were).
// Stopping: COLMAP's bundle_adjuster runs with zero tolerances up to its iteration limit; for COLMAP models
// lmhls stops at a relative cost change or step below 1e-12 (not the BAL path's 1e-6), see colmap_ba.cpp.
#pragma once

#include <string>

#include "host/ba/bal_problem.hpp"
#include "host/ba/ba_settings.hpp"
#include "host/colmap/colmap_model.hpp"

namespace lmhls::colmap {

struct ColmapBaArgs {
  std::string model, problem, out;
  ba::BaSettings settings;  // the options of `lmhls ba`, all of them
  bool json = false, quiet = false;
};

// The BAL problem of a model and what is needed to map it back.
struct BalMapping {
  ba::BalProblem problem;
  std::vector<std::uint32_t> image_of_camera;  // BAL camera -> image id
  std::vector<std::uint64_t> point_of_index;   // BAL point -> point id
};
BalMapping model_to_bal(const Model& model, const std::string& dir);
// The model with the parameters of `refined` (same layout as mapping.problem), cameras promoted / split
// as documented above, point errors recomputed.
Model bal_to_model(const Model& model, const BalMapping& mapping, const ba::BalProblem& refined);

int run_colmap_ba(const ColmapBaArgs& args);

}  // namespace lmhls::colmap
