// Strecha et al.'s `.camera` files (../shared/data/README.md), the calibrated truth of the fountain pair and
// of the COLMAP pose evaluation: K (3 lines), a line of zeros, R_file (camera-to-world, 3 lines), the centre
// C, then the image size (width height; optional here, the renderer of host/colmap writes it too). The
// camera is K [R | -R C] with R = R_file^T.
#pragma once

#include <Eigen/Core>

#include <string>

namespace lmhls::image {

struct StrechaCamera {
  Eigen::Matrix3d K, R;  // x ~ K (R X + t), R world-to-camera
  Eigen::Vector3d C;     // centre
  int width = 0, height = 0;  // 0 when the file has no size line
  Eigen::Vector3d t() const { return -R * C; }
};

// Nearest rotation (Frobenius norm): U diag(1, 1, det) V^T from the SVD.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M);

// Reads FILE. The files print 6 significant digits, so R_file is orthonormal to ~1e-6 only: R is the nearest
// rotation. Throws UserError naming the file: kInputMissing (cannot open), kInputMalformed (fewer than 24
// finite numbers, lines 5-7 not a rotation, a size line that is not two sides > 1).
StrechaCamera read_strecha_camera(const std::string& path);

}  // namespace lmhls::image
