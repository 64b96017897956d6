// lmhls.bundle_adjust, read_bal, write_bal: `lmhls ba` and its BAL I/O on numpy arrays.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <cstdint>
#include <optional>

#include "arrays.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/ba_settings.hpp"
#include "bindings.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/common/errors.hpp"

namespace lmhls::python {
namespace {

// The arrays as a BalProblem, with the rules parse_bal applies to a file (bal_problem.hpp: same classes and
// wording, the argument named instead of a line).
ba::BalProblem problem_of(const AnyArray& cameras, const AnyArray& points, const AnyArray& observations,
                          const AnyArray& camera_index, const AnyArray& point_index) {
  ba::BalProblem p;
  p.cameras = float_matrix(cameras, -1, 9, "cameras", "(C, 9) (w[3], t[3], f, k1, k2 per camera)");
  p.points = float_matrix(points, -1, 3, "points", "(P, 3)");
  p.observations = float_matrix(observations, -1, 2, "observations", "(O, 2) (x, y per observation)");
  p.num_cameras = int(cameras.shape(0));
  p.num_points = int(points.shape(0));
  p.num_observations = int(observations.shape(0));
  p.obs_camera = index_vector(camera_index, observations.shape(0), "camera_index");
  p.obs_point = index_vector(point_index, observations.shape(0), "point_index");
  const auto malformed = [](const std::string& what) { fail(ExitCode::kInputMalformed, what); };
  const std::string counts = ba::bal_counts_violation(p.num_cameras, p.num_points, p.num_observations);
  if (!counts.empty()) malformed(counts);
  auto finite = [&](const std::vector<double>& v, std::size_t width, const char* name) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]))
        malformed(std::string(name) + "[" + std::to_string(k / width) + "]: non-finite value");
  };
  finite(p.cameras, 9, "cameras");
  finite(p.points, 3, "points");
  finite(p.observations, 2, "observations");
  for (int o = 0; o < p.num_observations; ++o) {
    const std::string camera = ba::bal_index_violation("camera", p.obs_camera[o], p.num_cameras);
    if (!camera.empty()) malformed("camera_index[" + std::to_string(o) + "]: " + camera);
    const std::string point = ba::bal_index_violation("point", p.obs_point[o], p.num_points);
    if (!point.empty()) malformed("point_index[" + std::to_string(o) + "]: " + point);
  }
  const std::string coverage = ba::bal_coverage_violation(p);
  if (!coverage.empty()) malformed(coverage);
  return p;
}

nb::dict problem_dict(ba::BalProblem&& p) {
  nb::dict d;
  const std::size_t m = p.num_cameras, n = p.num_points, k = p.num_observations;
  d["cameras"] = to_numpy(std::move(p.cameras), {m, 9});
  d["points"] = to_numpy(std::move(p.points), {n, 3});
  d["observations"] = to_numpy(std::move(p.observations), {k, 2});
  d["camera_index"] = to_numpy(std::move(p.obs_camera), {k});
  d["point_index"] = to_numpy(std::move(p.obs_point), {k});
  return d;
}

nb::dict iteration_dict(const ba::IterationRecord& r) {
  nb::dict d;
  d["iteration"] = r.iteration;
  d["cost"] = r.cost;
  d["cost_change"] = r.cost_change;
  d["gradient_max"] = r.gradient_max;
  d["step_norm"] = r.step_norm;
  d["radius"] = r.radius;
  d["rho"] = r.rho;
  d["accepted"] = r.accepted;
  d["solve_failed"] = r.solve_failed;
  d["iteration_time_s"] = r.iteration_time_s;
  d["total_time_s"] = r.total_time_s;
  return d;
}

// A JSON value as the Python object json.loads would give for its text, except that non-finite numbers
// stay floats (the text would have them as null).
nb::object python_of(const nlohmann::json& j) {
  using Type = nlohmann::json::value_t;
  switch (j.type()) {
    case Type::object: {
      nb::dict d;
      for (const auto& [key, value] : j.items()) d[key.c_str()] = python_of(value);
      return d;
    }
    case Type::array: {
      nb::list l;
      for (const auto& value : j) l.append(python_of(value));
      return l;
    }
    case Type::string: {
      const std::string& s = j.get_ref<const std::string&>();
      return nb::str(s.data(), s.size());
    }
    case Type::boolean: return nb::bool_(j.get<bool>());
    case Type::number_integer: return nb::int_(j.get<std::int64_t>());
    case Type::number_unsigned: return nb::int_(j.get<std::uint64_t>());
    case Type::number_float: return nb::float_(j.get<double>());
    default: return nb::none();
  }
}

// The summary: the fields of `lmhls ba --json` that describe the run (ba::summary_json), plus the
// iteration log.
nb::dict summary_dict(const ba::BaResult& r, const ba::BalProblem& p, const ba::BaSettings& set) {
  nb::dict d = nb::borrow<nb::dict>(python_of(ba::summary_json(r, p, set, ba::SummaryFields::kFull)));
  nb::list log;
  for (const auto& it : r.log) log.append(iteration_dict(it));
  d["log"] = log;
  return d;
}

using OptStr = std::optional<std::string>;
using OptReal = std::optional<double>;

// Options left None keep the CLI's defaults; the values are checked as the CLI checks them (ba::to_options,
// same words), before the data.
nb::dict bundle_adjust(const AnyArray& cameras, const AnyArray& points, const AnyArray& observations,
                       const AnyArray& camera_index, const AnyArray& point_index, std::optional<int> max_iterations,
                       const OptStr& solver, const OptStr& precision, const OptStr& jacobian, const OptStr& loss,
                       OptReal loss_scale, OptReal pcg_tolerance, std::optional<int> pcg_max_iterations,
                       OptReal pcg_model_tolerance, OptReal function_tolerance, OptReal gradient_tolerance,
                       OptReal parameter_tolerance, const OptStr& backend, const OptStr& xclbin,
                       std::optional<int> threads, const OptStr& part) {
  ba::BaSettings set;
  assign_given(set.max_iterations, max_iterations, set.solver, solver, set.precision, precision, set.jacobian, jacobian,
               set.loss, loss, set.loss_scale, loss_scale, set.pcg_tolerance, pcg_tolerance, set.pcg_max_iterations,
               pcg_max_iterations, set.pcg_model_tolerance, pcg_model_tolerance, set.backend, backend, set.xclbin,
               xclbin, set.threads, threads, set.part, part);
  ba::BaOptions opt = ba::to_options(set);
  for (OptReal tol : {function_tolerance, gradient_tolerance, parameter_tolerance})
    if (tol && (!(*tol >= 0) || !std::isfinite(*tol))) fail(ExitCode::kUsage, "tolerances must be finite and >= 0");
  assign_given(opt.function_tolerance, function_tolerance, opt.gradient_tolerance, gradient_tolerance,
               opt.parameter_tolerance, parameter_tolerance);

  const ba::BalProblem problem = problem_of(cameras, points, observations, camera_index, point_index);
  ba::BaResult r;
  {
    nb::gil_scoped_release release;
    r = ba::bundle_adjust(problem, opt);
  }
  if (r.status == ba::BaStatus::kNonFinite) fail(ExitCode::kKernelFailure, "bundle_adjust: " + r.non_finite_reason);
  nb::dict d;
  d["summary"] = summary_dict(r, problem, set);
  const std::size_t m = r.refined.num_cameras, n = r.refined.num_points;
  d["cameras"] = to_numpy(std::move(r.refined.cameras), {m, 9});
  d["points"] = to_numpy(std::move(r.refined.points), {n, 3});
  return d;
}

nb::dict read_bal(const std::string& path) {
  ba::BalProblem p;
  {
    nb::gil_scoped_release release;
    p = ba::read_bal(path);
  }
  return problem_dict(std::move(p));
}

void write_bal(const std::string& path, const AnyArray& cameras, const AnyArray& points, const AnyArray& observations,
               const AnyArray& camera_index, const AnyArray& point_index) {
  const ba::BalProblem p = problem_of(cameras, points, observations, camera_index, point_index);
  nb::gil_scoped_release release;
  ba::write_bal(path, p);
}

}  // namespace

void bind_ba(nb::module_& m) {
  m.def("bundle_adjust", &bundle_adjust, nb::arg("cameras"), nb::arg("points"), nb::arg("observations"),
        nb::arg("camera_index"), nb::arg("point_index"), nb::kw_only(), nb::arg("max_iterations").none() = nb::none(),
        nb::arg("solver").none() = nb::none(), nb::arg("precision").none() = nb::none(),
        nb::arg("jacobian").none() = nb::none(), nb::arg("loss").none() = nb::none(),
        nb::arg("loss_scale").none() = nb::none(), nb::arg("pcg_tolerance").none() = nb::none(),
        nb::arg("pcg_max_iterations").none() = nb::none(), nb::arg("pcg_model_tolerance").none() = nb::none(),
        nb::arg("function_tolerance").none() = nb::none(),
        nb::arg("gradient_tolerance").none() = nb::none(), nb::arg("parameter_tolerance").none() = nb::none(),
        nb::arg("backend").none() = nb::none(), nb::arg("xclbin").none() = nb::none(),
        nb::arg("threads").none() = nb::none(), nb::arg("part").none() = nb::none(),
        "Bundle adjustment of `lmhls ba`; returns a dict (summary, cameras, points). Use lmhls.bundle_adjust.");
  m.def("read_bal", &read_bal, nb::arg("path"), "Reads a BAL file into a dict of arrays. Use lmhls.read_bal.");
  m.def("write_bal", &write_bal, nb::arg("path"), nb::arg("cameras"), nb::arg("points"), nb::arg("observations"),
        nb::arg("camera_index"), nb::arg("point_index"), "Writes a BAL file atomically. Use lmhls.write_bal.");
}

}  // namespace lmhls::python
