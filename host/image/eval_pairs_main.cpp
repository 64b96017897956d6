// lmhls_eval_pairs: accuracy of `lmhls refine IMG1 IMG2` (the real CLI, run as a child process) on every
// annotated pair under a data folder, against OpenCV's four robust estimators. Used by scripts/eval_pairs.sh.
//
//   lmhls_eval_pairs DATA_DIR --lmhls PATH [--opencv json|recompute|both|none] [--poselib SCRIPT [--seeds N]]
//                    [--our-seeds N] [--only NAME]... [-- CLI ARGS]
//
// Pairs (searched under DATA_DIR/pairs*/): <dir>/<name>_pts.txt with images <name>A.{png,jpg} and
// <name>B.{png,jpg}, annotated; fountain-P11/images/0004.jpg, 0005.jpg with gt_dense_cameras/*.camera,
// calibrated. The error of an F against each kind of truth is host/image/pair_truth.hpp's (the annotated
// measure is that of pairs-dev/OPENCV.json; recomputing OpenCV's estimators here reproduces its
// deterministic USAC figures on most pairs).
// OpenCV baselines: "json" = the figures of pairs-dev/OPENCV.json (OpenCV 4.6 on its own SIFT matches);
// "recompute" = the four estimators on the putative matches of our default front end, at the settings of
// that file (1 px, confidence 0.999, 1000 iterations). Ratios use the per-pair best of the four.
// PoseLib (--poselib scripts/poselib_fundamental.py): estimate_fundamental on the same putative matches, once
// per seed; its median and worst error per pair, and ours against its median.
// Everything after `--` is passed to `lmhls refine` (to measure a non-default pipeline on the same pairs).
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <tuple>

#include "host/common/errors.hpp"
#include "host/image/pair_pipeline.hpp"
#include "host/image/pair_truth.hpp"

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using lmhls::Match;

namespace {

using Truth = lmhls::image::PairTruth;

struct PairCase {
  std::string name, image1, image2;
  bool dev = false;  // under pairs-dev/, the development set (the rest is under pairs/)
  Truth truth;
};

double error_of(const Matrix3d& F, const Truth& t) { return lmhls::image::f_error_px(F, t); }

std::string image_of(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".png", ".jpg", ".jpeg", ".ppm", ".pgm"})
    if (fs::exists(dir / (stem + ext))) return (dir / (stem + ext)).string();
  return "";
}

// Short names as in OPENCV.json: the folder name without a "kusvod2-" prefix.
std::string short_name(const std::string& folder) {
  const std::string p = "kusvod2-";
  return folder.rfind(p, 0) == 0 ? folder.substr(p.size()) : folder;
}

std::vector<PairCase> find_pairs(const fs::path& root, std::vector<std::string>& skipped) {
  std::vector<fs::path> dirs;
  for (const auto& top : fs::directory_iterator(root))
    if (top.is_directory() && top.path().filename().string().rfind("pairs", 0) == 0)
      for (const auto& d : fs::directory_iterator(top.path()))
        if (d.is_directory()) dirs.push_back(d.path());
  std::sort(dirs.begin(), dirs.end(), [](const fs::path& a, const fs::path& b) {
    // pairs-dev/ first, then the other folders (pairs/: Kusvod2, fountain; pairs-heldout/); alphabetical inside
    const auto key = [](const fs::path& p) {
      const std::string set = p.parent_path().filename().string();
      return std::make_tuple(set != "pairs-dev", set, p.filename().string());
    };
    return key(a) < key(b);
  });
  std::vector<PairCase> out;
  for (const fs::path& d : dirs) {
    const std::string folder = d.filename().string();
    if (folder == "fountain-P11") {
      if (!fs::exists(d / "gt_dense_cameras/0004.jpg.camera")) continue;
      PairCase c;
      c.name = "fountain";
      c.image1 = (d / "images/0004.jpg").string();
      c.image2 = (d / "images/0005.jpg").string();
      c.truth = lmhls::image::calibrated_truth(
          lmhls::image::read_strecha_camera((d / "gt_dense_cameras/0004.jpg.camera").string()),
          lmhls::image::read_strecha_camera((d / "gt_dense_cameras/0005.jpg.camera").string()));
      out.push_back(c);
      continue;
    }
    for (const auto& f : fs::directory_iterator(d)) {
      const std::string file = f.path().filename().string();
      const std::string tail = "_pts.txt";
      if (file.size() <= tail.size() || file.compare(file.size() - tail.size(), tail.size(), tail) != 0) continue;
      const std::string stem = file.substr(0, file.size() - tail.size());
      PairCase c;
      c.name = short_name(folder);
      c.dev = d.parent_path().filename() == "pairs-dev";
      c.image1 = image_of(d, stem + "A");
      c.image2 = image_of(d, stem + "B");
      c.truth.annotated = lmhls::image::read_annotated_matches(f.path().string());
      if (c.image1.empty() || c.image2.empty()) {
        skipped.push_back(c.name + " (no images " + stem + "A/B next to " + file + ")");
        continue;
      }
      if (c.truth.annotated.empty()) {
        skipped.push_back(c.name + " (no flag-1 rows in " + file + ")");
        continue;
      }
      out.push_back(c);
    }
  }
  return out;
}

struct CliResult {
  int code = -1;
  nlohmann::json json;
  std::string err;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

Matrix3d matrix_of(const nlohmann::json& a) {
  Matrix3d M;
  for (int k = 0; k < 9; ++k) M(k / 3, k % 3) = a.at(k).get<double>();
  return M;
}

// Runs a shell command line; stdout parsed as JSON, the first line of stderr kept.
CliResult run_json_command(std::string cmd) {
  const fs::path err_file = fs::temp_directory_path() / ("lmhls_eval_" + std::to_string(::getpid()) + ".err");
  cmd += " 2>" + shell_quote(err_file.string());
  CliResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::string out;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  std::getline(e, r.err);
  fs::remove(err_file);
  if (!out.empty()) r.json = nlohmann::json::parse(out, nullptr, false);
  return r;
}

CliResult run_cli(const std::string& lmhls, const PairCase& c, const std::vector<std::string>& extra) {
  std::string cmd = shell_quote(lmhls) + " refine " + shell_quote(c.image1) + " " + shell_quote(c.image2) + " --json";
  for (const std::string& a : extra) cmd += " " + shell_quote(a);
  return run_json_command(cmd);
}

// PoseLib's estimate over seeds 0..seeds-1 on the matches m (scripts/poselib_fundamental.py): the error of
// each seed's F (infinite where PoseLib found none). Empty, with `why` set, when the script failed.
std::vector<double> poselib_errors(const std::string& python, const std::string& script, const std::vector<Match>& m,
                                   int seeds, const Truth& truth, std::string& why) {
  const fs::path file = fs::temp_directory_path() / ("lmhls_eval_" + std::to_string(::getpid()) + ".matches");
  {
    std::ofstream out(file);
    out << std::setprecision(17);
    for (const Match& p : m) out << p.x1 << " " << p.y1 << " " << p.x2 << " " << p.y2 << "\n";
  }
  const CliResult r = run_json_command(shell_quote(python) + " " + shell_quote(script) + " " +
                                       shell_quote(file.string()) + " --seeds " + std::to_string(seeds));
  fs::remove(file);
  std::vector<double> errors;
  if (r.code != 0 || !r.json.is_object() || !r.json.contains("F")) {
    why = r.err.empty() ? "exit " + std::to_string(r.code) : r.err;
    return errors;
  }
  for (const nlohmann::json& F : r.json["F"]) errors.push_back(F.is_array() ? error_of(matrix_of(F), truth) : INFINITY);
  return errors;
}

// One comparison (ours against a peer's error) tallied over a set of pairs.
struct Tally {
  std::vector<double> ratios;                             // ours / peer
  int within = 0;                                         // ours <= 1.05 x the reference estimator
  std::vector<std::string> above, worse_than_peer_worst;  // ratio above 1.25; ours above the peer's worst seed

  void add(const std::string& name, double ours, double peer, double reference, double peer_worst) {
    const double r = std::isfinite(ours) ? ours / peer : INFINITY;
    ratios.push_back(r);
    within += ours <= 1.05 * reference;
    if (!(r <= 1.25)) above.push_back(name);
    if (std::isfinite(peer_worst) && !(ours <= peer_worst)) worse_than_peer_worst.push_back(name);
  }
};

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const char* kMethods[4] = {"FM_RANSAC", "FM_LMEDS", "USAC_MAGSAC", "USAC_ACCURATE"};

double geomean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += std::log(x);
  return v.empty() ? NAN : std::exp(s / v.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of lmhls refine IMG1 IMG2 on annotated real pairs vs OpenCV's robust estimators"};
  std::string root, lmhls, opencv = "both", opencv_json, poselib, python = "python3";
  int seeds = 10, our_seeds = 1;
  std::vector<std::string> only, extra;
  app.add_option("data_dir", root, "folder holding pairs*/ (../shared/data)")->required();
  app.add_option("--lmhls", lmhls, "the lmhls binary")->required();
  app.add_option("--opencv", opencv, "OpenCV baseline: json | recompute | both | none")->capture_default_str();
  app.add_option("--opencv-json", opencv_json, "OpenCV figures (default DATA_DIR/pairs-dev/OPENCV.json)");
  app.add_option("--poselib", poselib,
                 "PoseLib's estimate_fundamental on our matches as a peer column: this script "
                 "(scripts/poselib_fundamental.py)");
  app.add_option("--python", python, "the Python that runs --poselib")->capture_default_str();
  app.add_option("--seeds", seeds, "--poselib: RANSAC seeds 0..N-1 per pair (median and worst)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--our-seeds", our_seeds,
                 "ours over the estimator's draws --seed 0..N-1 (0 = the default draw): median and worst")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--only", only, "evaluate only this pair (name as printed; repeatable)")->allow_extra_args(false);
  app.add_option("cli_args", extra, "after --: extra arguments of lmhls refine");
  app.allow_extras(false);
  CLI11_PARSE(app, argc, argv);
  try {
    if (!fs::is_directory(root)) {
      std::cout << "eval_pairs: " << root << " not found (real pairs are not part of the repository): skipping\n";
      return 0;
    }
    std::vector<std::string> skipped;
    std::vector<PairCase> cases = find_pairs(root, skipped);
    if (!only.empty())
      cases.erase(std::remove_if(cases.begin(), cases.end(),
                                 [&](const PairCase& c) {
                                   return std::find(only.begin(), only.end(), c.name) == only.end();
                                 }),
                  cases.end());
    for (const std::string& s : skipped) std::cout << "eval_pairs: skipping " << s << "\n";
    if (cases.empty()) {
      std::cout << "eval_pairs: no annotated pair under " << root << ": skipping\n";
      return 0;
    }
    nlohmann::json reference;
    if (opencv_json.empty()) opencv_json = (fs::path(root) / "pairs-dev/OPENCV.json").string();
    if ((opencv == "json" || opencv == "both") && fs::exists(opencv_json)) {
      std::ifstream in(opencv_json);
      reference = nlohmann::json::parse(in, nullptr, false);
    }
    const bool recompute = opencv == "recompute" || opencv == "both";

    std::cout << "Error of F (px): annotated pairs = RMS symmetric epipolar distance sqrt(d1^2+d2^2) of the flag-1 "
                 "correspondences; fountain = Zhang's symmetric distance to the true F.\n"
              << "ours = `lmhls refine IMG1 IMG2 --json";
    for (const std::string& a : extra) std::cout << " " << a;
    std::cout << "`; init = its F_initial; R/L/M/A = FM_RANSAC / FM_LMEDS / USAC_MAGSAC / USAC_ACCURATE "
              << "(json: " << (reference.is_object() ? opencv_json : std::string("none"))
              << (recompute ? "; rc: recomputed on our matches, 1 px, conf 0.999, 1000 it." : "") << ")\n";
    if (!poselib.empty())
      std::cout << "PL = PoseLib estimate_fundamental on our matches, max_epipolar_error 1 px, seeds 0-" << seeds - 1
                << ": median (PLmed) and worst (PLwst) error over the seeds.\n";
    if (our_seeds > 1)
      std::cout << "ours = the default draw (--seed 0); ourmed / ourwst = median and worst over --seed 0-" << our_seeds - 1
                << "; /PL = ourmed / PLmed, w/PLw = ourwst / PLwst.\n";
    else
      std::cout << "ours = the default draw only (--our-seeds N for the spread over draws).\n";
    std::cout << "* = a pair outside pairs-dev/, the development set (under pairs/ or pairs-heldout/)\n\n";
    auto col = [](double v, int w = 8, int p = 3) {
      std::ostringstream s;
      if (std::isfinite(v))
        s << std::fixed << std::setprecision(p) << std::setw(w) << v;
      else
        s << std::setw(w) << "-";
      return s.str();
    };
    std::cout << std::left << std::setw(9) << "pair" << std::right << std::setw(6) << "match" << std::setw(6)
              << "inl" << std::setw(5) << "exit" << std::setw(9) << "degen" << std::setw(8) << "ours" << std::setw(8)
              << "init" << std::setw(8) << "R" << std::setw(8) << "L" << std::setw(8) << "M" << std::setw(8) << "A"
              << std::setw(8) << "/best" << std::setw(8) << "/M";
    if (recompute) std::cout << std::setw(8) << "rcR" << std::setw(8) << "rcL" << std::setw(8) << "rcM" << std::setw(8)
                             << "rcA" << std::setw(8) << "/rcbest" << std::setw(7) << "/rcM";
    if (our_seeds > 1) std::cout << std::setw(8) << "ourmed" << std::setw(8) << "ourwst";
    if (!poselib.empty()) std::cout << std::setw(8) << "PLmed" << std::setw(8) << "PLwst" << std::setw(7) << "/PL";
    if (our_seeds > 1 && !poselib.empty()) std::cout << std::setw(7) << "w/PLw";
    std::cout << "\n";
    // Tallies per set of pairs: every pair, those of pairs-dev/, those of pairs/.
    const char* kSets[3] = {"all pairs", "pairs-dev/ (the development set)",
                            "outside pairs-dev/ (pairs/, pairs-heldout/: not tuned on)"};
    Tally vs_json[3], vs_rc[3], vs_pl[3], worst_vs_pl[3];
    std::vector<std::string> degenerate;
    for (const PairCase& c : cases) {
      const CliResult cli = run_cli(lmhls, c, extra);
      double ours = NAN, init = NAN;
      std::string degen = "-";
      int matches = 0, inliers = 0;
      if (cli.json.is_object() && cli.json.contains("F")) {
        ours = error_of(matrix_of(cli.json["F"]), c.truth);
        if (cli.json.contains("F_initial")) init = error_of(matrix_of(cli.json["F_initial"]), c.truth);
        if (cli.json.contains("degenerate") && cli.json["degenerate"].is_string())
          degen = cli.json["degenerate"].get<std::string>();
        matches = cli.json.value("matches", 0);
        inliers = cli.json.value("inliers", 0);
      }
      // The other draws of our estimator (--seed s): the error of each, infinite where the run gave no F.
      std::vector<double> our_errors{std::isfinite(ours) ? ours : INFINITY};
      for (int s = 1; s < our_seeds; ++s) {
        std::vector<std::string> args = extra;
        args.insert(args.end(), {"--seed", std::to_string(s)});
        const CliResult other = run_cli(lmhls, c, args);
        our_errors.push_back(other.json.is_object() && other.json.contains("F")
                                 ? error_of(matrix_of(other.json["F"]), c.truth)
                                 : INFINITY);
      }
      const double our_median = median_of(our_errors);
      const double our_worst = *std::max_element(our_errors.begin(), our_errors.end());
      double json_m[4] = {NAN, NAN, NAN, NAN}, rc[4] = {NAN, NAN, NAN, NAN};
      const std::string key = c.name;
      if (reference.is_object() && reference["pairs"].contains(key))
        for (int k = 0; k < 4; ++k) json_m[k] = reference["pairs"][key]["methods"].value(kMethods[k], NAN);
      double pl_median = NAN, pl_worst = NAN;
      std::string pl_failure;
      if (recompute || !poselib.empty()) {
        // Our default front end's putative matches (same code and options as `lmhls refine`, its size
        // policy included).
        const lmhls::image::PairOptions o;
        const lmhls::image::Features f1 = lmhls::image::detect_sift(
            lmhls::image::load_grayscale(c.image1, o.max_size), o.max_features, c.image1);
        const lmhls::image::Features f2 = lmhls::image::detect_sift(
            lmhls::image::load_grayscale(c.image2, o.max_size), o.max_features, c.image2);
        const std::vector<Match> m = lmhls::image::match_features(f1, f2, o.match).matches;
        const lmhls::image::InitMethod methods[4] = {
            lmhls::image::InitMethod::kRansac, lmhls::image::InitMethod::kLmeds, lmhls::image::InitMethod::kMagsac,
            lmhls::image::InitMethod::kAccurate};
        for (int k = 0; recompute && k < 4; ++k) {
          Matrix3d F;
          if (lmhls::image::opencv_fundamental(m, methods[k], 1.0, 0.999, 1000, 0, F, nullptr))
            rc[k] = error_of(F, c.truth);
        }
        if (!poselib.empty()) {
          const std::vector<double> e = poselib_errors(python, poselib, m, seeds, c.truth, pl_failure);
          if (!e.empty()) {
            pl_median = median_of(e);
            pl_worst = *std::max_element(e.begin(), e.end());
          }
        }
      }
      const double best = std::min({json_m[0], json_m[1], json_m[2], json_m[3]}, [](double a, double b) {
        return std::isnan(b) || a < b;
      });
      double rcbest = NAN;
      for (double v : rc) rcbest = std::isfinite(v) && !(v >= rcbest) ? v : rcbest;
      std::cout << std::left << std::setw(9) << (c.name + (c.dev ? "" : "*")) << std::right << std::setw(6) << matches << std::setw(6)
                << inliers << std::setw(5) << cli.code << std::setw(9) << degen << col(ours) << col(init);
      for (double v : json_m) std::cout << col(v);
      std::cout << col(ours / best, 8, 2) << col(ours / json_m[2], 8, 2);
      if (recompute) {
        for (double v : rc) std::cout << col(v);
        std::cout << col(ours / rcbest, 8, 2) << col(ours / rc[2], 7, 2);
      }
      // Against PoseLib, median against median when ours ran over several draws.
      const double ours_vs_pl = our_seeds > 1 ? our_median : ours;
      if (our_seeds > 1) std::cout << col(our_median) << col(our_worst);
      if (!poselib.empty()) std::cout << col(pl_median) << col(pl_worst) << col(ours_vs_pl / pl_median, 7, 2);
      if (our_seeds > 1 && !poselib.empty()) std::cout << col(our_worst / pl_worst, 7, 2);
      std::cout << "\n";
      if (!pl_failure.empty()) std::cout << "  (" << c.name << ": PoseLib: " << pl_failure << ")\n";
      if (!std::isfinite(ours)) std::cout << "  (" << c.name << ": exit " << cli.code << ": " << cli.err << ")\n";
      // A pair we report as degenerate (exit 6: F not determined, H given) is not an F estimate: listed
      // apart, outside the ratios.
      if (degen != "-") {
        degenerate.push_back(c.name + " (" + degen + ")");
        continue;
      }
      for (const int set : {0, c.dev ? 1 : 2}) {
        if (std::isfinite(best)) vs_json[set].add(c.name, ours, best, json_m[2], NAN);
        if (std::isfinite(rcbest)) vs_rc[set].add(c.name, ours, rcbest, rc[2], NAN);
        if (std::isfinite(pl_median)) vs_pl[set].add(c.name, ours_vs_pl, pl_median, pl_median, pl_worst);
        if (our_seeds > 1 && std::isfinite(pl_worst)) worst_vs_pl[set].add(c.name, our_worst, pl_worst, pl_worst, NAN);
      }
    }
    auto list = [](const std::vector<std::string>& v) {
      std::string s;
      for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
      return s.empty() ? std::string("none") : s;
    };
    std::cout << std::fixed << std::setprecision(3);
    std::cout << "\nreported degenerate (F not determined; exit 6, H in the JSON), not in the ratios: " << list(degenerate)
              << "\n";
    for (int set = 0; set < 3; ++set) {
      if (vs_json[set].ratios.empty() && vs_rc[set].ratios.empty() && vs_pl[set].ratios.empty()) continue;
      std::cout << "\n" << kSets[set] << ":\n";
      const Tally& j = vs_json[set];
      if (!j.ratios.empty())
        std::cout << "  vs OPENCV.json (" << j.ratios.size() << " pairs): geometric mean ours/best " << geomean(j.ratios)
                  << "; within 1.05x of USAC_MAGSAC on " << j.within << "/" << j.ratios.size()
                  << "; above 1.25x best: " << list(j.above) << "\n";
      const Tally& r = vs_rc[set];
      if (!r.ratios.empty())
        std::cout << "  vs OpenCV recomputed on our matches (" << r.ratios.size() << " pairs): geometric mean ours/best "
                  << geomean(r.ratios) << "; within 1.05x of USAC_MAGSAC on " << r.within << "/" << r.ratios.size()
                  << "; above 1.25x best: " << list(r.above) << "\n";
      const Tally& l = vs_pl[set];
      if (!l.ratios.empty())
        std::cout << "  vs PoseLib on our matches (" << l.ratios.size() << " pairs, median over " << seeds
                  << " seeds): geometric mean ours/PoseLib " << geomean(l.ratios)
                  << "; above 1.25x PoseLib: " << list(l.above)
                  << "; ours" << (our_seeds > 1 ? " (median)" : "") << " worse than PoseLib's worst seed: "
                  << list(l.worse_than_peer_worst) << "\n";
      const Tally& w = worst_vs_pl[set];
      if (!w.ratios.empty())
        std::cout << "  worst draw against worst draw (ours over " << our_seeds << " seeds, PoseLib over " << seeds
                  << "): geometric mean " << geomean(w.ratios) << "; above 1.25x: " << list(w.above) << "\n";
    }
    return 0;
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls_eval_pairs: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
}
