#include "host/colmap/pose_evaluation.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "host/common/errors.hpp"

namespace lmhls::colmap {
namespace {

using image::nearest_rotation;

// Rotation angle from the quaternion, 2 atan2(|v|, |w|): accurate for small angles, where acos((tr - 1) / 2)
// loses half the digits (an error of 1e-6 in the trace is 0.1 degrees).
double angle_deg(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(nearest_rotation(R));
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w())) * 180 / M_PI;
}
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

void summarise(std::vector<double> v, double& mean, double& median, double& max) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  double s = 0;
  for (double x : v) s += x;
  mean = s / v.size();
  median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  max = v.back();
}

}  // namespace

std::map<std::uint32_t, TrueCamera> read_strecha_cameras(const std::string& dir, const Model& model) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) fail(ExitCode::kInputMissing, dir + ": not a folder");
  std::map<std::uint32_t, TrueCamera> out;
  for (const auto& [id, im] : model.images) {
    const std::string path = (std::filesystem::path(dir) / (im.name + ".camera")).string();
    if (std::filesystem::exists(path, ec)) out[id] = read_strecha_camera(path);
  }
  return out;
}

PoseErrors evaluate_poses(const Model& model, const std::map<std::uint32_t, TrueCamera>& truth) {
  PoseErrors e;
  e.registered = static_cast<int>(model.images.size());
  std::vector<std::uint32_t> ids;
  for (const auto& [id, t] : truth)
    if (model.images.count(id)) ids.push_back(id);
  e.with_truth = static_cast<int>(ids.size());
  const int n = e.with_truth;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      e.truth_extent = std::max(e.truth_extent, (truth.at(ids[i]).C - truth.at(ids[j]).C).norm());
  if (n >= 2) {
    // Rotation of the alignment from the orientations: R_a maximises tr(R_a M), M = sum R_est^T R_true (so
    // that R_est R_a^T is closest to R_true in the Frobenius norm), R_a = V U^T from M = U S V^T.
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (std::uint32_t id : ids) M += model.images.at(id).R().transpose() * truth.at(id).R;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
    const Eigen::Matrix3d Ra = svd.matrixV() * D * svd.matrixU().transpose();
    // Scale and translation from the centres with R_a fixed (linear least squares).
    Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_true = Eigen::Vector3d::Zero();
    for (std::uint32_t id : ids) mean_est += model.images.at(id).centre(), mean_true += truth.at(id).C;
    mean_est /= n;
    mean_true /= n;
    double num = 0, den = 0;
    for (std::uint32_t id : ids) {
      const Eigen::Vector3d a = Ra * (model.images.at(id).centre() - mean_est), b = truth.at(id).C - mean_true;
      num += a.dot(b);
      den += a.squaredNorm();
    }
    e.scale = den > 0 ? num / den : 0;
    std::vector<double> pos, rot;
    for (std::uint32_t id : ids) {
      const Eigen::Vector3d C = e.scale * Ra * (model.images.at(id).centre() - mean_est) + mean_true;
      pos.push_back((C - truth.at(id).C).norm());
      rot.push_back(angle_deg(truth.at(id).R * (model.images.at(id).R() * Ra.transpose()).transpose()));
    }
    e.aligned = true;
    summarise(pos, e.position_mean, e.position_median, e.position_max);
    summarise(rot, e.rotation_mean_deg, e.rotation_median_deg, e.rotation_max_deg);
  }
  std::vector<double> rel_rot, rel_dir;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const ModelImage &a = model.images.at(ids[i]), &b = model.images.at(ids[j]);
      const TrueCamera &ta = truth.at(ids[i]), &tb = truth.at(ids[j]);
      const Eigen::Matrix3d rel_est = b.R() * a.R().transpose(), rel_true = tb.R * ta.R.transpose();
      rel_rot.push_back(angle_deg(rel_true.transpose() * rel_est));
      rel_dir.push_back(angle_deg(a.R() * (b.centre() - a.centre()), ta.R * (tb.C - ta.C)));
    }
  double unused = 0;
  summarise(rel_rot, e.relative_rotation_mean_deg, unused, e.relative_rotation_max_deg);
  summarise(rel_dir, e.relative_direction_mean_deg, unused, e.relative_direction_max_deg);
  return e;
}

nlohmann::json pose_errors_json(const PoseErrors& e) {
  nlohmann::json j;
  j["registered"] = e.registered;
  j["with_truth"] = e.with_truth;
  j["aligned"] = e.aligned;
  j["truth_extent"] = e.truth_extent;
  if (e.aligned) {
    j["scale"] = e.scale;
    j["position_error"] = {{"mean", e.position_mean}, {"median", e.position_median}, {"max", e.position_max}};
    j["rotation_error_deg"] = {{"mean", e.rotation_mean_deg}, {"median", e.rotation_median_deg}, {"max", e.rotation_max_deg}};
  }
  j["relative_rotation_error_deg"] = {{"mean", e.relative_rotation_mean_deg}, {"max", e.relative_rotation_max_deg}};
  j["relative_direction_error_deg"] = {{"mean", e.relative_direction_mean_deg}, {"max", e.relative_direction_max_deg}};
  return j;
}

}  // namespace lmhls::colmap
