// lmhls_gen_bal: writes a synthetic BAL problem (host/ba/synthetic.hpp) and optionally its truth.
#include <CLI/CLI.hpp>

#include <iostream>

#include "host/ba/synthetic.hpp"
#include "host/common/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lmhls_gen_bal: synthetic BAL problems with known truth"};
  lmhls::ba::SyntheticOptions o;
  std::string out, truth_out, visibility = "banded";
  app.add_option("--cameras", o.cameras, "number of cameras (2..100000)")->required();
  app.add_option("--points", o.points, "number of points (>= cameras)")->required();
  app.add_option("--noise", o.noise_px, "observation noise, pixels (default 0.5)");
  app.add_option("--seed", o.seed, "random seed (default 1)");
  app.add_option("--visibility", visibility,
                 "banded (default: windows of consecutive cameras, a video sequence) | collection (landmarks with "
                 "uneven popularity and heavy-tailed tracks, a photo collection)");
  app.add_option("--min-views", o.min_views, "banded: fewest cameras per point (default 2)");
  app.add_option("--max-views", o.max_views, "banded: most cameras per point (default 6)");
  app.add_option("--perturb-rotation", o.perturb_rotation, "initial rotation error, rad (default 2e-3)");
  app.add_option("--perturb-translation", o.perturb_translation, "initial translation error (default 2e-2)");
  app.add_option("--perturb-focal", o.perturb_focal, "initial relative focal error (default 2e-3)");
  app.add_option("--perturb-point", o.perturb_point, "initial point error (default 2e-2)");
  app.add_option("--out", out, "output BAL file (initial parameters)")->required();
  app.add_option("--truth-out", truth_out, "also write the problem at the true parameters");
  CLI11_PARSE(app, argc, argv);
  try {
    if (visibility == "banded")
      o.visibility = lmhls::ba::VisibilityKind::kBanded;
    else if (visibility == "collection")
      o.visibility = lmhls::ba::VisibilityKind::kCollection;
    else
      lmhls::fail(lmhls::ExitCode::kUsage, "--visibility: expected banded or collection, got '" + visibility + "'");
    const auto p = lmhls::ba::make_synthetic(o);
    lmhls::ba::write_bal(out, p.initial);
    if (!truth_out.empty()) lmhls::ba::write_bal(truth_out, p.truth);
    std::cerr << "lmhls_gen_bal: " << out << ": " << p.initial.num_cameras << " cameras, " << p.initial.num_points
              << " points, " << p.initial.num_observations << " observations, initial cost "
              << lmhls::ba::bal_cost(p.initial) << ", cost at truth " << lmhls::ba::bal_cost(p.truth) << "\n";
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls_gen_bal: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
