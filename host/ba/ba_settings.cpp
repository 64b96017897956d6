#include "host/ba/ba_settings.hpp"

#include <cmath>
#include <cstdio>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"
#include "host/common/number_text.hpp"

namespace lmhls::ba {
namespace {

[[noreturn]] void bad(const std::string& flag, const std::string& expected, const std::string& got) {
  fail(ExitCode::kUsage, flag + ": expected " + expected + ", got " + got);
}

}  // namespace

BaOptions to_options(const BaSettings& s) {
  BaOptions o;
  if (s.max_iterations < 0)
    fail(ExitCode::kUsage, "--max-iterations: " + std::to_string(s.max_iterations) + " is negative (must be >= 0)");
  o.max_iterations = s.max_iterations;
  if (s.precision != "double" && s.precision != "float")
    bad("--precision", "double or float", "'" + printable(s.precision) + "'");
  o.use_float = s.precision == "float";
  if (s.jacobian == "analytic")
    o.jacobian = sba::JacobianMode::kAnalytic;
  else if (s.jacobian == "fd")
    o.jacobian = sba::JacobianMode::kCentralDifference;
  else
    bad("--jacobian", "analytic or fd", "'" + printable(s.jacobian) + "'");
  o.solver = parse_solver(s.solver);
  if (!(s.pcg_tolerance > 0 && s.pcg_tolerance < 1)) bad("--pcg-tolerance", "a value in (0, 1)", short_number(s.pcg_tolerance));
  if (s.pcg_max_iterations < 1 || s.pcg_max_iterations > kPcgMaxIterations)
    bad("--pcg-max-iterations", "1.." + std::to_string(kPcgMaxIterations), std::to_string(s.pcg_max_iterations));
  if (!(s.pcg_model_tolerance >= 0 && s.pcg_model_tolerance < 1))
    bad("--pcg-model-tolerance", "a value in [0, 1)", short_number(s.pcg_model_tolerance));
  if (s.threads < 0 || s.threads > 1024)
    bad("--threads", "0 (every hardware thread) .. 1024", std::to_string(s.threads));
  o.threads = s.threads;
  o.device.backend = device::parse_backend(s.backend);
  o.device.xclbin = s.xclbin;
  o.device.part = device::parse_part(s.part);
  o.device.board_memory_bytes = device::part_spec(o.device.part).external_bytes;
  if (!s.xclbin.empty() && o.device.backend != device::Backend::kXrt)
    fail(ExitCode::kUsage, "--xclbin is read by --backend xrt only (the backend is " + s.backend + ")");
  const std::string conflict = jacobian_backend_conflict(o);
  if (!conflict.empty()) fail(ExitCode::kUsage, conflict);
  o.pcg.tolerance = s.pcg_tolerance;
  o.pcg.max_iterations = s.pcg_max_iterations;
  o.pcg.model_tolerance = s.pcg_model_tolerance;
  if (s.loss == "none")
    o.loss = RobustLoss::kNone;
  else if (s.loss == "huber")
    o.loss = RobustLoss::kHuber;
  else if (s.loss == "cauchy")
    o.loss = RobustLoss::kCauchy;
  else
    bad("--loss", "none, huber or cauchy", "'" + printable(s.loss) + "'");
  if (!(s.loss_scale > 0) || !std::isfinite(s.loss_scale))
    bad("--loss-scale", "a positive number of pixels", short_number(s.loss_scale));
  o.loss_scale = s.loss_scale;
  return o;
}

}  // namespace lmhls::ba
