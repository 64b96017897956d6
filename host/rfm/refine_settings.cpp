#include "host/rfm/refine_settings.hpp"

#include <cstddef>

#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"

namespace lmhls {
namespace {

template <class E>
struct Choice {
  const char* name;
  E value;
};

// The value named `s` among the choices of option `flag`.
template <class E, std::size_t N>
E parse_choice(const char* flag, const std::string& s, const Choice<E> (&choices)[N]) {
  std::string names;
  for (const Choice<E>& c : choices) {
    if (s == c.name) return c.value;
    names += (names.empty() ? "" : ", ") + std::string(c.name);
  }
  fail(ExitCode::kUsage, std::string(flag) + ": '" + printable(s) + "' is not one of " + names);
}

constexpr Choice<RobustLoss> kLosses[] = {{"none", RobustLoss::kNone}, {"huber", RobustLoss::kHuber},
                                          {"cauchy", RobustLoss::kCauchy}};
constexpr Choice<RfmResidual> kResiduals[] = {{"symmetric", RfmResidual::kSymmetric}, {"sampson", RfmResidual::kSampson}};

template <class E, std::size_t N>
const char* name_of(E value, const Choice<E> (&choices)[N]) {
  for (const Choice<E>& c : choices)
    if (c.value == value) return c.name;
  return "unknown";
}

}  // namespace

const char* loss_name(RobustLoss loss) { return name_of(loss, kLosses); }
const char* residual_name(RfmResidual residual) { return name_of(residual, kResiduals); }

RfmArch parse_arch(const std::string& s) {
  return parse_choice<RfmArch>("--arch", s, {{"seed", RfmArch::kSeed}, {"stream", RfmArch::kStream}});
}
Precision parse_precision(const std::string& s) {
  return parse_choice<Precision>("--precision", s, {{"double", Precision::kDouble}, {"float", Precision::kFloat}});
}
RobustLoss parse_loss(const std::string& s) {
  return parse_choice<RobustLoss>("--loss", s, kLosses);
}
RfmResidual parse_residual(const std::string& s) {
  return parse_choice<RfmResidual>("--residual", s, kResiduals);
}
LmSolver parse_solver(const std::string& s) {
  return parse_choice<LmSolver>("--solver", s, {{"ldlt", LmSolver::kLdlt}, {"row-reduction", LmSolver::kRowReduction}});
}

void add_refine_options(CLI::App& app, RefineSettings& s) {
  app.add_option("--arch", s.arch, "Kernel architecture: seed | stream")->capture_default_str();
  app.add_option("--precision", s.precision, "Kernel scalar type: double | float")->capture_default_str();
  app.add_option("--residual", s.residual, "Residual: symmetric | sampson")->capture_default_str();
  app.add_option("--loss", s.loss, "Robust loss: none | huber | cauchy")->capture_default_str();
  app.add_option("--loss-scale", s.loss_scale, "Robust loss scale, pixels")->capture_default_str();
  app.add_option("--solver", s.solver, "Stage-7 solver: ldlt | row-reduction")
      ->check(CLI::IsMember({"ldlt", "row-reduction"}))
      ->capture_default_str();
  app.add_option("--max-iterations", s.max_iterations, "LM iteration limit")->capture_default_str();
  app.add_option("--backend", s.backend,
                 "Where the kernel runs: template (the C++ kernel on this CPU) | csim (the shipped top in "
                 "C-simulation) | xrt (the shipped top on a board, with --xclbin)")
      ->capture_default_str();
  app.add_option("--xclbin", s.xclbin, "--backend xrt: the FPGA binary holding the top (docs/deploy.md)");
  app.add_option("--device", s.device, "--backend xrt: the device index")->capture_default_str();
  app.add_option("--part", s.part,
                 "the board hw_model prices (its memory, DSP48 budget and host link): kc705 (the seed's) | u55c")
      ->capture_default_str();
}

RefineOptions to_options(const RefineSettings& s) {
  RefineOptions o;
  o.arch = parse_arch(s.arch);
  o.precision = parse_precision(s.precision);
  o.residual = parse_residual(s.residual);
  o.loss = parse_loss(s.loss);
  o.loss_scale_px = s.loss_scale;
  o.solver = parse_solver(s.solver);
  o.max_iterations = s.max_iterations;
  o.device.backend = device::parse_backend(s.backend);
  o.device.xclbin = s.xclbin;
  o.device.device = s.device;
  o.device.part = device::parse_part(s.part);
  o.device.board_memory_bytes = device::part_spec(o.device.part).external_bytes;
  if (!s.xclbin.empty() && o.device.backend != device::Backend::kXrt)
    fail(ExitCode::kUsage, "--xclbin is read by --backend xrt only (the backend is " + s.backend + ")");
  return o;
}

}  // namespace lmhls
