#include "host/image/strecha_camera.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <fstream>

#include "host/common/errors.hpp"

namespace lmhls::image {

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

StrechaCamera read_strecha_camera(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(ExitCode::kInputMissing, path + ": cannot open for reading");
  double v[24];
  for (double& x : v)
    if (!(in >> x) || !std::isfinite(x))
      fail(ExitCode::kInputMalformed, path + ": expected 24 numbers (K, a zero line, R, C) in Strecha's format");
  StrechaCamera c;
  Eigen::Matrix3d R_file;
  for (int k = 0; k < 9; ++k) c.K(k / 3, k % 3) = v[k];
  for (int k = 0; k < 9; ++k) R_file(k / 3, k % 3) = v[12 + k];
  c.R = R_file.transpose();
  c.C = Eigen::Vector3d(v[21], v[22], v[23]);
  if (std::abs(c.R.determinant() - 1) > 1e-3 || (c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3)
    fail(ExitCode::kInputMalformed, path + ": lines 5-7 are not a rotation");
  c.R = nearest_rotation(c.R);
  double w = 0, h = 0;
  if (in >> w) {
    if (!(in >> h) || !(w > 1) || !(h > 1) || w > 1e6 || h > 1e6)
      fail(ExitCode::kInputMalformed, path + ": line 9 is not an image size (width height)");
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
  }
  return c;
}

}  // namespace lmhls::image
