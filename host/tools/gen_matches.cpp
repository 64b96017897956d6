// lmhls_gen_matches: writes a synthetic two-view match file and its true F (see synthetic_two_view.hpp).
//   lmhls_gen_matches --matches N --noise PX --seed S --out matches.txt --F-out F_true.txt
#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>

#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/rfm/synthetic_two_view.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate a deterministic synthetic two-view match set"};
  lmhls::TwoViewSpec spec;
  std::string out, f_out;
  app.add_option("--matches", spec.matches, "Number of matches")->check(CLI::Range(8, 100000));
  app.add_option("--noise", spec.noise_px, "Gaussian pixel noise (sigma)");
  app.add_option("--seed", spec.seed, "Random seed");
  app.add_option("--rotation", spec.rotation_deg, "Rotation of camera 2, degrees");
  app.add_option("--baseline", spec.baseline, "Baseline, scene units (depths 4..10)");
  app.add_option("--outliers", spec.outlier_fraction, "Fraction of matches replaced by outliers");
  app.add_option("--out", out, "Match file to write")->required();
  app.add_option("--F-out", f_out, "True F file to write");
  CLI11_PARSE(app, argc, argv);
  try {
    const lmhls::TwoView tv = lmhls::make_two_view(spec);
    lmhls::write_file_atomically(out, [&](std::ostream& s) {
      s << "# lmhls synthetic two-view matches: n=" << spec.matches << " noise=" << spec.noise_px
        << "px seed=" << spec.seed << " rotation=" << spec.rotation_deg << "deg\n# x1 y1 x2 y2 (pixels)\n";
      s << std::fixed << std::setprecision(4);
      for (const auto& m : tv.noisy) s << m.x1 << " " << m.y1 << " " << m.x2 << " " << m.y2 << "\n";
    });
    if (!f_out.empty())
      lmhls::write_file_atomically(f_out, [&](std::ostream& s) {
        s << std::setprecision(17);
        for (int r = 0; r < 3; ++r) s << tv.F_true(r, 0) << " " << tv.F_true(r, 1) << " " << tv.F_true(r, 2) << "\n";
      });
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls_gen_matches: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
