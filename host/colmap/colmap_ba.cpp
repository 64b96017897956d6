#include "host/colmap/colmap_ba.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <array>
#include <map>
#include <set>

#include "host/ba/ba_report.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"
#include "host/common/number_text.hpp"

namespace lmhls::colmap {
namespace {

const Eigen::Matrix3d kFlip = Eigen::Vector3d(1, -1, -1).asDiagonal();

constexpr int kSimplePinhole = 0, kPinhole = 1, kSimpleRadial = 2, kRadial = 3, kOpencv = 4, kOpencvFisheye = 5;

// What a COLMAP parameter is, for the refine options: focal length, principal point or extra (distortion).
enum class ParamKind { kFocal, kPrincipal, kExtra };
ParamKind param_kind(int model, int k) {
  const bool simple = model == kSimplePinhole || model == kSimpleRadial || model == kRadial;
  const int focal = simple ? 1 : 2;
  return k < focal ? ParamKind::kFocal : k < focal + 2 ? ParamKind::kPrincipal : ParamKind::kExtra;
}
bool refined(ParamKind kind, const ColmapRefine& r) {
  return kind == ParamKind::kFocal ? r.focal_length : kind == ParamKind::kPrincipal ? r.principal_point : r.extra_params;
}

// BAL camera (f, k1, k2; pixels from the principal point): which COLMAP parameter each of its 3 intrinsics
// copies, -1 held at 0 (SIMPLE_PINHOLE, SIMPLE_RADIAL, RADIAL: the models BAL's camera is).
std::array<int, 3> bal_slots(int model) {
  switch (model) {
    case kSimpleRadial: return {0, 3, -1};
    case kRadial: return {0, 3, 4};
    default: return {0, -1, -1};
  }
}
// OpenCV camera (fx, fy, cx, cy, four distortion terms): which COLMAP parameter each of its 8 intrinsics
// copies, -1 held at 0. A model with one focal length puts it in both fx and fy (one free parameter, two
// places), and its radial terms are OPENCV's k1, k2 with p1 = p2 = 0 (the same distortion).
std::array<int, 8> opencv_slots(int model) {
  switch (model) {
    case kSimplePinhole: return {0, 0, 1, 2, -1, -1, -1, -1};
    case kPinhole: return {0, 1, 2, 3, -1, -1, -1, -1};
    case kSimpleRadial: return {0, 0, 1, 2, 3, -1, -1, -1};
    case kRadial: return {0, 0, 1, 2, 3, 4, -1, -1};
    default: return {0, 1, 2, 3, 4, 5, 6, 7};  // OPENCV, OPENCV_FISHEYE
  }
}

bool mapped(int model) { return model >= kSimplePinhole && model <= kOpencvFisheye; }

// The kernels' camera model for this model and these refine options: BAL's where it is COLMAP's
// parameterisation exactly -- SIMPLE_PINHOLE, SIMPLE_RADIAL and RADIAL with the principal point held -- so
// the shipped tops can run it; otherwise COLMAP's own (OPENCV_FISHEYE for fisheye cameras, OPENCV for the
// rest). One camera model per problem: fisheye cameras beside others are refused.
ba::CameraModel kernel_camera_model(const Model& m, const std::vector<std::uint32_t>& cameras_used,
                                    const ColmapRefine& refine, const std::string& name) {
  bool bal = !refine.principal_point, fisheye = false, other = false;
  std::uint32_t fisheye_id = 0, other_id = 0;
  for (std::uint32_t id : cameras_used) {
    const int model = m.cameras.at(id).model;
    if (!mapped(model))
      fail(ExitCode::kInputMalformed, name + ": camera " + std::to_string(id) + " is " + camera_model_name(model) +
                                          "; lmhls ba adjusts SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV and "
                                          "OPENCV_FISHEYE");
    if (model == kPinhole || model == kOpencv || model == kOpencvFisheye) bal = false;
    (model == kOpencvFisheye ? fisheye : other) = true;
    (model == kOpencvFisheye ? fisheye_id : other_id) = id;
  }
  if (fisheye && other)
    fail(ExitCode::kInputMalformed, name + ": camera " + std::to_string(fisheye_id) + " is OPENCV_FISHEYE and camera " +
                                        std::to_string(other_id) + " is " + camera_model_name(m.cameras.at(other_id).model) +
                                        "; lmhls ba adjusts one camera family per model (fisheye or not)");
  if (fisheye) return ba::CameraModel::kOpencvFisheye;
  return bal ? ba::CameraModel::kBal : ba::CameraModel::kOpencv;
}

Eigen::Vector3d angle_axis(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}
Eigen::Matrix3d rotation(const double* w) {
  const Eigen::Vector3d v(w[0], w[1], w[2]);
  return v.norm() > 0 ? Eigen::AngleAxisd(v.norm(), v / v.norm()).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

}  // namespace

BalMapping model_to_bal(const Model& m, const std::string& dir, const ColmapRefine& refine) {
  const std::string name = printable(dir, 400);
  BalMapping out;
  ba::BalProblem& p = out.problem;
  std::map<std::uint32_t, int> camera_index;
  // Images with at least one observation become the problem's cameras, in id order.
  std::set<std::uint32_t> observed;
  for (const auto& [id, pt] : m.points)
    for (const auto& [image, idx] : pt.track) observed.insert(image);
  std::vector<std::uint32_t> cameras_used;
  for (std::uint32_t id : observed) cameras_used.push_back(m.images.at(id).camera_id);
  p.camera_model = kernel_camera_model(m, cameras_used, refine, name);
  const bool bal = p.camera_model == ba::CameraModel::kBal;
  const int width = ba::camera_params(p.camera_model);
  // Free parameters (host/ba/free_parameters.hpp): each image's pose its own (or held); each parameter of a
  // COLMAP camera one free parameter shared by every image of it, unless `refine` holds its kind; the
  // intrinsics the model lacks held at 0.
  ba::FreeParameters& free = out.free;
  free.width = width;
  std::map<std::uint32_t, std::vector<int>> free_of_camera;  // COLMAP camera -> free index of each param (-1: held)
  for (std::uint32_t id : observed) {
    const ModelImage& im = m.images.at(id);
    const ModelCamera& camera = m.cameras.at(im.camera_id);
    const std::vector<double>& cp = camera.params;
    const bool two_focal = param_kind(camera.model, 1) == ParamKind::kFocal;
    if (!(cp[0] > 0) || (two_focal && !(cp[1] > 0)))
      fail(ExitCode::kInputMalformed, name + ": camera " + std::to_string(im.camera_id) + " has a non-positive focal length");
    camera_index[id] = static_cast<int>(out.image_of_camera.size());
    out.image_of_camera.push_back(id);
    for (int k = 0; k < 6; ++k) free.index.push_back(refine.extrinsics ? free.count++ : -1);
    auto [it, first] = free_of_camera.try_emplace(im.camera_id, std::vector<int>(cp.size(), -1));
    if (first)
      for (std::size_t k = 0; k < cp.size(); ++k)
        if (refined(param_kind(camera.model, static_cast<int>(k)), refine)) it->second[k] = free.count++;
    std::vector<int> slots;
    if (bal) {
      const std::array<int, 3> s3 = bal_slots(camera.model);
      slots.assign(s3.begin(), s3.end());
    } else {
      const std::array<int, 8> s8 = opencv_slots(camera.model);
      slots.assign(s8.begin(), s8.end());
    }
    for (int s : slots) free.index.push_back(s >= 0 ? it->second[s] : -1);
    // BAL: y up and the camera looking down -z (R_b = D R, t_b = D t, header); COLMAP's own pose otherwise.
    const Eigen::Matrix3d R = bal ? Eigen::Matrix3d(kFlip * im.R()) : im.R();
    const Eigen::Vector3d t = bal ? Eigen::Vector3d(kFlip * im.tvec) : im.tvec;
    const Eigen::Vector3d w = angle_axis(R);
    for (double v : {w.x(), w.y(), w.z(), t.x(), t.y(), t.z()}) p.cameras.push_back(v);
    for (int s : slots) p.cameras.push_back(s >= 0 ? cp[s] : 0.0);
  }
  int point_index = 0;
  for (const auto& [id, pt] : m.points) {
    out.point_of_index.push_back(id);
    for (int k = 0; k < 3; ++k) p.points.push_back(pt.xyz[k]);
    for (const auto& [image, idx] : pt.track) {
      const ModelImage& im = m.images.at(image);
      p.obs_camera.push_back(camera_index.at(image));
      p.obs_point.push_back(point_index);
      const Eigen::Vector2d& xy = im.xy[idx];
      if (bal) {
        // From the principal point, y up.
        const ModelCamera& c = m.cameras.at(im.camera_id);
        const double cx = c.params[1], cy = c.params[2];
        p.observations.push_back(xy.x() - cx);
        p.observations.push_back(-(xy.y() - cy));
      } else {
        p.observations.push_back(xy.x());
        p.observations.push_back(xy.y());
      }
    }
    ++point_index;
  }
  p.num_cameras = static_cast<int>(out.image_of_camera.size());
  p.num_points = point_index;
  p.num_observations = static_cast<int>(p.obs_camera.size());
  if (p.num_cameras < 2 || p.num_observations == 0)
    fail(ExitCode::kTooFewData, name + ": " + std::to_string(p.num_cameras) +
                                    " images with observations (bundle adjustment needs at least 2)");
  return out;
}

Model bal_to_model(const Model& m, const BalMapping& map, const ba::BalProblem& r) {
  Model out = m;
  const bool bal = r.camera_model == ba::CameraModel::kBal;
  const int width = ba::camera_params(r.camera_model);
  for (int j = 0; j < r.num_cameras; ++j) {
    const double* c = &r.cameras[static_cast<std::size_t>(width) * j];
    ModelImage& im = out.images.at(map.image_of_camera[j]);
    const Eigen::Matrix3d R = rotation(c);
    const Eigen::Vector3d t(c[3], c[4], c[5]);
    im.qvec = matrix_to_quaternion(bal ? Eigen::Matrix3d(kFlip * R) : R);
    im.tvec = bal ? Eigen::Vector3d(kFlip * t) : t;
    // The camera keeps its id and model; every image of it carries the same copy of each parameter, so the
    // first place that copies a parameter gives its value (held ones are the input's).
    const ModelCamera& old = m.cameras.at(im.camera_id);
    std::vector<double>& p = out.cameras.at(im.camera_id).params;
    if (bal) {
      const std::array<int, 3> slots = bal_slots(old.model);
      for (int s = 2; s >= 0; --s)
        if (slots[s] >= 0) p[slots[s]] = c[6 + s];
    } else {
      const std::array<int, 8> slots = opencv_slots(old.model);
      for (int s = 7; s >= 0; --s)
        if (slots[s] >= 0) p[slots[s]] = c[6 + s];
    }
  }
  for (std::size_t i = 0; i < map.point_of_index.size(); ++i)
    out.points.at(map.point_of_index[i]).xyz = Eigen::Vector3d(r.points[3 * i], r.points[3 * i + 1], r.points[3 * i + 2]);
  update_point_errors(out);
  return out;
}

int run_colmap_ba(const ColmapBaArgs& a) {
  if (!a.problem.empty()) fail(ExitCode::kUsage, "ba: give either a BAL problem or --colmap-model DIR, not both");
  ba::BaOptions opt = ba::to_options(a.settings);
  // COLMAP's bundle_adjuster runs Ceres with zero function, gradient and parameter tolerances up to its
  // iteration limit; SfM models are flat along focal length and distortion, where a step that lowers the
  // cost by less than 1e-6 of it (the BAL default) still leaves reprojection error on the table. So for
  // COLMAP models only near-stationarity stops lmhls: relative cost change below 1e-12, step below 1e-12.
  opt.function_tolerance = 1e-12;
  opt.parameter_tolerance = 1e-12;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!a.out.empty()) {
    if (fs::exists(a.out, ec) && fs::exists(a.model, ec) && fs::equivalent(a.out, a.model, ec))
      fail(ExitCode::kOutputUnwritable, printable(a.out, 400) + ": is the input model (lmhls never overwrites its input)");
    if (fs::exists(a.out, ec) && !(fs::is_directory(a.out, ec) && fs::is_empty(a.out, ec)))
      fail(ExitCode::kOutputUnwritable, printable(a.out, 400) + ": exists and is not an empty folder (a model is never overwritten)");
    fs::path parent = fs::path(a.out).lexically_normal().parent_path();
    if (parent.empty()) parent = ".";
    if (!fs::is_directory(parent, ec)) fail(ExitCode::kOutputUnwritable, printable(a.out, 400) + ": folder " + printable(parent.string(), 400) + " does not exist");
  }
  Model model = read_model(a.model);
  const double stored_error = mean_point_error(model);
  const BalMapping map = model_to_bal(model, a.model, a.refine);
  if (map.problem.camera_model != ba::CameraModel::kBal && opt.device.backend != device::Backend::kTemplate)
    fail(ExitCode::kUsage, printable(a.model, 400) + ": --backend " + device::backend_name(opt.device.backend) +
                               ": the shipped tops take BAL cameras (f, k1, k2, the principal point held), and this "
                               "model is adjusted in COLMAP's " + ba::camera_model_name(map.problem.camera_model) +
                               " model (" + (a.refine.principal_point ? "the principal point refined" : "its cameras' models") +
                               "): use --backend template");
  opt.free = map.free;
  if (!map.free.identity() && a.settings.solver != "auto" && a.settings.solver != "sparse" &&
      a.settings.solver != "matrix-free")
    std::cerr << "lmhls: " << printable(a.model, 400) << ": warning: --solver " << printable(a.settings.solver, 40)
              << " does not take shared or held camera parameters; the reduced system over the free parameters is "
                 "factored by CHOLMOD (sparse)\n";
  Model initial = model;
  update_point_errors(initial);
  const double initial_error = mean_point_error(initial);

  std::ostream& log = a.json ? std::cerr : std::cout;
  if (!a.quiet)
    log << "lmhls ba: " << a.model << ": " << map.problem.num_cameras << " images, " << map.problem.num_points
        << " points, " << map.problem.num_observations << " observations; mean reprojection error "
        << format_number("%.6f", initial_error) << " px\n";
  ba::IterationCallback cb;
  if (!a.quiet)
    cb = [&](const ba::IterationRecord& r) {
      log << format_number("%4.0f", r.iteration) << format_number(" cost % .6e", r.cost) << format_number("  change % .2e", r.cost_change)
          << format_number("  |g| % .2e", r.gradient_max) << format_number("  %.3f s", r.total_time_s) << ba::rejection_note(r)
          << "\n";
    };
  const ba::BaResult r = ba::bundle_adjust(map.problem, opt, cb);
  if (r.status == ba::BaStatus::kNonFinite) fail(ExitCode::kKernelFailure, printable(a.model, 400) + ": " + r.non_finite_reason + "; nothing adjusted");
  if (!r.precision_warning.empty())
    std::cerr << "lmhls: " << printable(a.model, 400) << ": warning: " << r.precision_warning << "\n";
  const Model refined = bal_to_model(model, map, r.refined);
  const double final_error = mean_point_error(refined);
  if (!a.out.empty()) write_model(refined, a.out, model.binary);
  if (a.json) {
    nlohmann::json j = ba::summary_json(r, map.problem, a.settings, ba::SummaryFields::kColmap);
    j["model"] = a.model;
    j["out"] = a.out;
    j["stored_mean_reprojection_error_px"] = stored_error;
    j["initial_mean_reprojection_error_px"] = initial_error;
    j["final_mean_reprojection_error_px"] = final_error;
    // What was adjusted besides poses and points, in COLMAP's terms, and how many parameters that made.
    j["refined"] = {{"focal_length", a.refine.focal_length},
                    {"principal_point", a.refine.principal_point},
                    {"extra_params", a.refine.extra_params},
                    {"extrinsics", a.refine.extrinsics},
                    {"cameras", model.cameras.size()},
                    {"free_camera_parameters", map.free.count},
                    {"kernel_camera_model", ba::camera_model_name(map.problem.camera_model)}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "status: " << ba::status_name(r.status) << "\n"
              << "initial cost: " << format_number("%.6e", r.initial_cost) << "\n"
              << "final cost: " << format_number("%.6e", r.final_cost) << "\n"
              << "mean reprojection error: " << format_number("%.6f", initial_error) << " -> " << format_number("%.6f", final_error)
              << " px\n"
              << "iterations: " << r.iterations << " (" << r.successful << " successful), solver " << r.solver << "\n"
              << "time: " << format_number("%.3f", r.time_s) << " s\n";
    if (!a.out.empty()) std::cout << "model written to " << printable(a.out, 400) << "\n";
  }
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace lmhls::colmap
