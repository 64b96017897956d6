// lmhls.refine_fundamental: the match-file path of `lmhls refine` on numpy arrays.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "host/common/errors.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/refine_settings.hpp"

namespace lmhls::python {
namespace {

// The CLI's `refine --json` object plus F and the per-match residuals as arrays.
nb::dict result_dict(RefineResult&& r) {
  nb::dict d;
  d["json"] = to_json(r).dump();
  std::vector<double> F(9);
  for (int k = 0; k < 9; ++k) F[k] = r.F(k / 3, k % 3);
  d["F"] = to_numpy(std::move(F), {3, 3});
  const std::size_t n = r.residuals_px.size();
  d["residuals_px"] = to_numpy(std::move(r.residuals_px), {n});
  return d;
}

using OptStr = std::optional<std::string>;

// Options left None keep the CLI's defaults; the values are checked as the CLI checks them (to_options,
// same words).
nb::dict refine(const AnyArray& x1, const AnyArray& x2, std::optional<AnyArray> F0, const OptStr& arch,
                const OptStr& precision, const OptStr& residual, const OptStr& loss, std::optional<double> loss_scale,
                const OptStr& solver, std::optional<int> max_iterations, const OptStr& backend,
                const OptStr& xclbin, const OptStr& part) {
  // Options first, as the CLI checks its command line before reading input.
  RefineSettings set;
  assign_given(set.arch, arch, set.precision, precision, set.residual, residual, set.loss, loss, set.loss_scale,
               loss_scale, set.solver, solver, set.max_iterations, max_iterations, set.backend, backend, set.xclbin,
               xclbin, set.part, part);
  const RefineOptions o = to_options(set);

  const std::vector<double> p1 = float_matrix(x1, -1, 2, "x1", "(N, 2) (pixel x, y per row)");
  const std::vector<double> p2 = float_matrix(x2, long(x1.shape(0)), 2, "x2", "(N, 2) like x1, N = " + std::to_string(x1.shape(0)));
  std::vector<Match> matches(p1.size() / 2);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    matches[i] = {p1[2 * i], p1[2 * i + 1], p2[2 * i], p2[2 * i + 1]};
    if (!std::isfinite(p1[2 * i]) || !std::isfinite(p1[2 * i + 1]) || !std::isfinite(p2[2 * i]) || !std::isfinite(p2[2 * i + 1]))
      fail(ExitCode::kInputMalformed, "x1, x2: row " + std::to_string(i) + ": non-finite coordinate");
  }
  if (matches.size() < 8)
    fail(ExitCode::kTooFewData, "x1, x2: " + std::to_string(matches.size()) + " matches, at least 8 are needed");
  std::optional<Eigen::Matrix3d> F_init;
  if (F0) {
    const std::vector<double> f = float_matrix(*F0, 3, 3, "F0", "(3, 3)");
    Eigen::Matrix3d F;
    for (int k = 0; k < 9; ++k) F(k / 3, k % 3) = f[k];
    if (!F.allFinite()) fail(ExitCode::kInputMalformed, "F0: non-finite entry");
    if (!(F.norm() > 0)) fail(ExitCode::kInputMalformed, "F0: the matrix is zero");
    F_init = F;
  }
  RefineResult r;
  {
    nb::gil_scoped_release release;
    r = refine_fundamental(matches, F_init ? *F_init : eight_point_fundamental(matches), o);
  }
  return result_dict(std::move(r));
}

}  // namespace

void bind_refine(nb::module_& m) {
  m.def("refine_fundamental", &refine, nb::arg("x1"), nb::arg("x2"), nb::arg("F0").none() = nb::none(), nb::kw_only(),
        nb::arg("arch").none() = nb::none(), nb::arg("precision").none() = nb::none(),
        nb::arg("residual").none() = nb::none(), nb::arg("loss").none() = nb::none(),
        nb::arg("loss_scale").none() = nb::none(), nb::arg("solver").none() = nb::none(),
        nb::arg("max_iterations").none() = nb::none(), nb::arg("backend").none() = nb::none(),
        nb::arg("xclbin").none() = nb::none(), nb::arg("part").none() = nb::none(),
        "Refines F on matches x1[i] <-> x2[i] with the RFM kernel; returns a dict (json, F, residuals_px). "
        "Use lmhls.refine_fundamental, which documents the options.");
  m.def("refine_max_matches", &refine_max_matches, "Largest number of matches the host kernel instance holds.");
}

}  // namespace lmhls::python
