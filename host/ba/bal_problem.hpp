// Bundle Adjustment in the Large (BAL) problems: reading, writing and the in-memory form.
//
// File format (Agarwal et al., grail.cs.washington.edu/projects/bal):
//   <num_cameras> <num_points> <num_observations>
//   <camera_index> <point_index> <x> <y>           num_observations lines
//   <camera parameter>                             9 * num_cameras values: w[3], t[3], f, k1, k2
//   <point parameter>                              3 * num_points values
// Values are whitespace separated; the reader does not depend on line breaks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hls/common/robust_loss.hpp"

namespace lmhls::ba {

// The camera model of a problem's cameras, as the kernels see it (their Camera, hls/sba): BAL files have
// BAL cameras (hls/sba/jacobian.hpp, BalCamera: angle-axis, translation, f, k1, k2); a COLMAP model whose
// cameras need more (OPENCV, OPENCV_FISHEYE, a refined principal point) is adjusted in COLMAP's own
// projection (hls/sba/opencv_camera.hpp: angle-axis, translation, fx, fy, cx, cy, four distortion terms;
// host/colmap/colmap_ba.hpp). Only BAL cameras are written as BAL text.
enum class CameraModel { kBal, kOpencv, kOpencvFisheye };
int camera_params(CameraModel model);              // parameters per camera: 9, 14, 14
const char* camera_model_name(CameraModel model);  // "BAL", "OPENCV", "OPENCV_FISHEYE"

struct BalProblem {
  int num_cameras = 0, num_points = 0, num_observations = 0;
  std::vector<int> obs_camera, obs_point;  // per observation, file order
  std::vector<double> observations;        // x, y per observation
  CameraModel camera_model = CameraModel::kBal;
  std::vector<double> cameras;             // camera_params(camera_model) per camera
  std::vector<double> points;              // 3 per point
};

// Parses BAL text. `name` is used in error messages. Throws UserError(kInputMalformed) on a malformed
// file: counts that are negative, absurd or larger than the text can hold (checked before allocating),
// truncated content, a non-number, a non-finite value, an index out of range, a camera or a point without
// an observation, or trailing content.
BalProblem parse_bal(const std::string& text, const std::string& name);

// The structural rules of a BAL problem, shared by parse_bal and the Python module (a problem given as
// arrays). Each gives the violation in words, or an empty string when the rule holds; the caller puts in
// front where it is (the file and line, or the array and element) and fails with kInputMalformed.
//   counts positive:  "counts must be positive (cameras 0, points 3, observations 5)"
std::string bal_counts_violation(long long cameras, long long points, long long observations);
//   an observation's camera or point index in [0, count):  "camera index 7 out of range [0, 5)" (kind "camera")
std::string bal_index_violation(const char* kind, long long index, long long count);
//   every camera and point observed (obs_camera, obs_point in range):  "camera 3 has no observation", for
//   the first camera without one, else the first such point
std::string bal_coverage_violation(const BalProblem& problem);

// Reads a BAL file: UserError(kInputMissing) if it cannot be opened, else as parse_bal.
BalProblem read_bal(const std::string& path);

// Writes `problem` (BAL cameras) as BAL text (17 significant digits, so a written problem reads back
// identical), atomically: a failed write leaves no partial file. Other camera models: std::logic_error.
void write_bal(const std::string& path, const BalProblem& problem);
std::string format_bal(const BalProblem& problem);

// Cost 1/2 sum |x^_ij - x_ij|^2 of a problem at its current parameters, in double, in its camera model.
double bal_cost(const BalProblem& problem);

// Robust cost 1/2 sum rho(|x^_ij - x_ij|^2) with loss `loss` (hls/common/robust_loss.hpp, the SBA kernels'
// Cauchy logarithm) at scale `scale` pixels, in double; bal_cost for the squared loss. What the adjuster
// reports as its costs.
double bal_cost(const BalProblem& problem, RobustLoss loss, double scale);

}  // namespace lmhls::ba
