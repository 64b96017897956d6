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

// Radial terms of the COLMAP models mapped: SIMPLE_PINHOLE and PINHOLE none, SIMPLE_RADIAL k1, RADIAL k1, k2.
int distortion_terms(int model) { return model == 2 ? 1 : model == 3 ? 2 : 0; }

struct Intrinsics {
  double f, cx, cy, k1, k2, aspect;  // aspect = fy / fx
};

Intrinsics intrinsics_of(const ModelCamera& c, const std::string& name) {
  const std::vector<double>& p = c.params;
  switch (c.model) {
    case 0: return {p[0], p[1], p[2], 0, 0, 1};
    case 1: return {p[0], p[2], p[3], 0, 0, p[1] / p[0]};
    case 2: return {p[0], p[1], p[2], p[3], 0, 1};
    case 3: return {p[0], p[1], p[2], p[3], p[4], 1};
    default:
      fail(ExitCode::kInputMalformed, name + ": camera " + std::to_string(c.id) + " is " + camera_model_name(c.model) +
                                          "; lmhls ba maps SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL and RADIAL");
  }
}

}  // namespace

BalMapping model_to_bal(const Model& m, const std::string& dir, const ColmapRefine& refine) {
  const std::string name = printable(dir, 400);
  BalMapping out;
  ba::BalProblem& p = out.problem;
  std::map<std::uint32_t, int> camera_index;
  // Images with at least one observation become BAL cameras, in id order.
  std::set<std::uint32_t> observed;
  for (const auto& [id, pt] : m.points)
    for (const auto& [image, idx] : pt.track) observed.insert(image);
  // Free parameters (host/ba/free_parameters.hpp): each image's pose its own (or held); f, and the distortion terms
  // its COLMAP model has, one per COLMAP camera, shared by every image of it (unless `refine` holds them);
  // the terms the model lacks held at 0.
  ba::FreeParameters& free = out.free;
  std::map<std::uint32_t, std::array<int, 3>> intrinsics_of_camera;  // COLMAP camera -> free f, k1, k2 (-1: held)
  for (std::uint32_t id : observed) {
    const ModelImage& im = m.images.at(id);
    const ModelCamera& camera = m.cameras.at(im.camera_id);
    const Intrinsics in = intrinsics_of(camera, name);
    if (!(in.f > 0) || !(in.aspect > 0))
      fail(ExitCode::kInputMalformed, name + ": camera " + std::to_string(im.camera_id) + " has a non-positive focal length");
    camera_index[id] = static_cast<int>(out.image_of_camera.size());
    out.image_of_camera.push_back(id);
    for (int k = 0; k < 6; ++k) free.index.push_back(refine.extrinsics ? free.count++ : -1);
    auto [it, first] = intrinsics_of_camera.try_emplace(im.camera_id, std::array<int, 3>{-1, -1, -1});
    if (first) {
      if (refine.focal_length) it->second[0] = free.count++;
      if (refine.extra_params)
        for (int k = 1; k <= distortion_terms(camera.model); ++k) it->second[k] = free.count++;
    }
    for (int k = 0; k < 3; ++k) free.index.push_back(it->second[k]);
    const Eigen::Matrix3d Rb = kFlip * im.R();
    const Eigen::Vector3d tb = kFlip * im.tvec;
    const Eigen::AngleAxisd aa(Rb);
    const Eigen::Vector3d w = aa.angle() * aa.axis();
    for (double v : {w.x(), w.y(), w.z(), tb.x(), tb.y(), tb.z(), in.f, in.k1, in.k2}) p.cameras.push_back(v);
  }
  int point_index = 0;
  for (const auto& [id, pt] : m.points) {
    out.point_of_index.push_back(id);
    for (int k = 0; k < 3; ++k) p.points.push_back(pt.xyz[k]);
    for (const auto& [image, idx] : pt.track) {
      const ModelImage& im = m.images.at(image);
      const Intrinsics in = intrinsics_of(m.cameras.at(im.camera_id), name);
      p.obs_camera.push_back(camera_index.at(image));
      p.obs_point.push_back(point_index);
      p.observations.push_back(im.xy[idx].x() - in.cx);
      p.observations.push_back(-(im.xy[idx].y() - in.cy) / in.aspect);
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
  for (int j = 0; j < r.num_cameras; ++j) {
    const double* c = &r.cameras[9 * j];
    ModelImage& im = out.images.at(map.image_of_camera[j]);
    const Eigen::Vector3d w(c[0], c[1], c[2]);
    const Eigen::Matrix3d Rb =
        w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    im.qvec = matrix_to_quaternion(kFlip * Rb);
    im.tvec = kFlip * Eigen::Vector3d(c[3], c[4], c[5]);
    // The camera keeps its id and model; every image of it carries the same copy of f, k1, k2.
    const ModelCamera& old = m.cameras.at(im.camera_id);
    const Intrinsics in = intrinsics_of(old, "");
    std::vector<double>& p = out.cameras.at(im.camera_id).params;
    switch (old.model) {
      case 0: p = {c[6], in.cx, in.cy}; break;
      case 1: p = {c[6], c[6] * in.aspect, in.cx, in.cy}; break;
      case 2: p = {c[6], in.cx, in.cy, c[7]}; break;
      default: p = {c[6], in.cx, in.cy, c[7], c[8]}; break;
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
  if (a.refine.principal_point)
    fail(ExitCode::kUsage, "ba: --refine-principal-point 1: not supported, the principal point is held (the kernels' "
                           "camera model measures pixels from it)");
  const BalMapping map = model_to_bal(model, a.model, a.refine);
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
                    {"principal_point", false},
                    {"extra_params", a.refine.extra_params},
                    {"extrinsics", a.refine.extrinsics},
                    {"cameras", model.cameras.size()},
                    {"free_camera_parameters", map.free.count}};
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
