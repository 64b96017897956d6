#include "host/rfm/refine_settings.hpp"

namespace lmhls {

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
  return o;
}

}  // namespace lmhls
