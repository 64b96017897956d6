// The bundle adjuster and its SBA kernels fed arbitrary BAL problems, finite or not.
//
// Input layout: a few bytes choose a small synthetic problem (2-4 cameras, a handful of points, a seed) and
// the options (solver dense / sparse / auto / kernel, float or double, analytic or central-difference
// Jacobian, 0-3 iterations); the rest is a list of edits, each setting one observation, camera parameter
// or point coordinate to a value from the input (raw IEEE bits, so NaN, Inf and huge values appear, or a
// 16-bit fixed-point number). The problem stays structurally valid (what parse_bal guarantees); its
// numbers are arbitrary.
//
// Properties (host/ba/bundle_adjuster.hpp):
//  - the status is one of the documented ones;
//  - non_finite exactly when a value of the problem is not finite in the working precision or the initial
//    cost is not finite, and then nothing is adjusted and the reason is given;
//  - otherwise the reported final cost is the cost the result evaluates to (bal_cost of `refined`, never
//    lower), it is finite, it is not above the initial cost (LM accepts only decreases; in float the
//    adjuster returns the start, with a precision warning, when float's steps raised the double cost),
//    every refined parameter is finite, and the iteration counts are consistent.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"

using namespace lmhls;

namespace {
double value(fuzz::Bytes& in) {
  const std::uint8_t tag = in.byte();
  if (tag % 3 == 0) return in.raw<double>();
  return double(in.raw<std::int16_t>()) / 128.0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  ba::SyntheticOptions so;
  so.cameras = 2 + in.byte() % 3;
  so.points = so.cameras + in.byte() % 6;
  so.min_views = 2;
  so.max_views = 3;
  so.seed = in.byte();
  const std::uint8_t config = in.byte();
  ba::BaOptions opt;
  opt.solver = static_cast<ba::SolverKind>(config % 4);
  opt.use_float = config & 4;
  opt.jacobian = (config & 8) ? sba::JacobianMode::kCentralDifference : sba::JacobianMode::kAnalytic;
  opt.max_iterations = (config >> 4) % 4;
  // Bits 6 and 7: PCG instead of the solver above, and a robust loss (Huber or Cauchy by the seed's
  // parity, scale 1 or 4 px).
  if (config & 64) opt.solver = ba::SolverKind::kPcg;
  if (config & 128) {
    opt.loss = (so.seed & 1) ? RobustLoss::kHuber : RobustLoss::kCauchy;
    opt.loss_scale = (so.seed & 2) ? 4.0 : 1.0;
  }
  ba::BalProblem p = ba::make_synthetic(so).initial;
  while (in.left() >= 3) {
    const std::uint8_t which = in.byte(), index = in.byte();
    const double v = value(in);
    switch (which % 3) {
      case 0: p.observations[index % p.observations.size()] = v; break;
      case 1: p.cameras[index % p.cameras.size()] = v; break;
      default: p.points[index % p.points.size()] = v; break;
    }
  }
  // Every value finite in the working precision (a finite 1e159 is inf in float)?
  const auto finite_in_t = [&](const std::vector<double>& v) {
    for (double x : v)
      if (!std::isfinite(opt.use_float ? double(float(x)) : x)) return false;
    return true;
  };
  const bool values_finite = finite_in_t(p.cameras) && finite_in_t(p.points) && finite_in_t(p.observations);
  const auto cost_of = [&](const ba::BalProblem& q) { return ba::bal_cost(q, opt.loss, opt.loss_scale); };
  const bool initial_finite = values_finite && std::isfinite(cost_of(p));
  ba::BaResult r;
  try {
    r = ba::bundle_adjust(p, opt);
  } catch (const UserError& e) {
    fuzz::check_message(e, "", {ExitCode::kInputMalformed});
    return 0;
  }
  const char* status = ba::status_name(r.status);
  if (std::getenv("LMHLS_FUZZ_VERBOSE"))
    std::fprintf(stderr, "ba: %d cameras, %d points, %s%s%s, %d/%d iterations, cost %g -> %g\n", p.num_cameras,
                 p.num_points, status, r.non_finite_reason.empty() ? "" : ": ", r.non_finite_reason.c_str(),
                 r.successful, r.iterations, r.initial_cost, r.final_cost);
  static const char* kStatuses[] = {"converged_function", "converged_gradient", "converged_parameter",
                                    "max_iterations", "failed", "non_finite"};
  bool known = false;
  for (const char* s : kStatuses) known = known || std::string(status) == s;
  FUZZ_CHECK(known, "undocumented status %s", status);
  FUZZ_CHECK(r.iterations >= 0 && r.iterations <= opt.max_iterations && r.successful <= r.iterations,
             "iterations %d, successful %d, limit %d", r.iterations, r.successful, opt.max_iterations);
  // The adjuster evaluates the cost with the kernels (in T, its own summation order), bal_cost on the host in
  // double: near overflow (a cost above 1e300) the two may disagree on finiteness, and in float a
  // double-finite cost may overflow. Only clear disagreements are violations.
  const double host_initial = cost_of(p);
  const bool borderline = opt.use_float || !(std::abs(host_initial) < 1e300);
  if (r.status == ba::BaStatus::kNonFinite) {
    FUZZ_CHECK(!initial_finite || borderline, "non_finite status with a finite initial cost %g", host_initial);
    FUZZ_CHECK(!r.non_finite_reason.empty(), "non_finite status without a reason");
    // Nothing adjusted: every parameter is the input's, rounded to the working precision (NaN stays NaN).
    const auto same = [&](const std::vector<double>& got, const std::vector<double>& given) {
      for (std::size_t k = 0; k < given.size(); ++k) {
        const double want = opt.use_float ? double(float(given[k])) : given[k];
        if (!(got[k] == want || (std::isnan(got[k]) && std::isnan(want)))) return false;
      }
      return got.size() == given.size();
    };
    FUZZ_CHECK(same(r.refined.cameras, p.cameras) && same(r.refined.points, p.points), "non_finite result was adjusted");
    return 0;
  }
  FUZZ_CHECK(values_finite, "status %s with a value not finite in the working precision", status);
  FUZZ_CHECK(initial_finite || borderline, "finite status %s with a non-finite initial cost", status);
  // The kernels' own sum, whatever the host's says: a finite status has a finite initial cost (a sum of
  // finite terms can overflow; fuzz/regressions/ba_kernel/cost_sum_overflows.bin).
  FUZZ_CHECK(std::isfinite(r.initial_cost), "status %s with initial cost %g", status, r.initial_cost);
  const double evaluated = cost_of(r.refined);
  FUZZ_CHECK(r.final_cost >= evaluated, "reports %.17g, evaluates to %.17g", r.final_cost, evaluated);
  FUZZ_CHECK(std::isfinite(r.final_cost), "final cost %g with status %s", r.final_cost, status);
  // In double the initial cost comes from the kernels, the final one from bal_cost: the same sum in another
  // order, so 1e-9 relative (far above n eps for these few observations). In float both are bal_cost in
  // double, of the float-rounded start and of the result, and the adjuster returns the start when float's
  // steps raised the double cost (values float cannot evaluate faithfully, such as rotations of 1e16 rad;
  // fuzz/regressions/ba_kernel/float_unfaithful_*.bin, float_cost_rose_within_1e-3.bin): no slack.
  const double slack = opt.use_float ? 0.0 : 1e-9 * std::abs(r.initial_cost) + 1e-300;
  FUZZ_CHECK(r.final_cost <= r.initial_cost + slack, "cost rose: %.17g -> %.17g (%s)", r.initial_cost, r.final_cost,
             opt.use_float ? "float" : "double");
  FUZZ_CHECK(opt.use_float || r.precision_warning.empty(), "precision warning in double: %s", r.precision_warning.c_str());
  if (!r.precision_warning.empty()) {
    bool start = true;
    for (std::size_t k = 0; k < p.cameras.size(); ++k) start = start && r.refined.cameras[k] == double(float(p.cameras[k]));
    for (std::size_t k = 0; k < p.points.size(); ++k) start = start && r.refined.points[k] == double(float(p.points[k]));
    FUZZ_CHECK(start, "precision warning but the result is not the start: %s", r.precision_warning.c_str());
  }
  // Every value was finite in the working precision (checked above), so every refined one is.
  const auto check = [&](const std::vector<double>& got, const char* what) {
    for (std::size_t k = 0; k < got.size(); ++k)
      FUZZ_CHECK(std::isfinite(got[k]), "non-finite refined %s %zu", what, k);
  };
  check(r.refined.cameras, "camera parameter");
  check(r.refined.points, "point coordinate");
  return 0;
}
