// `lmhls colmap ...`: lmhls as stages of a COLMAP pipeline (docs/colmap.md).
//   lmhls colmap verify --database DB [--jobs N] [refine options]   two-view verification with the RFM kernel
//   lmhls colmap evaluate --model DIR --truth DIR                  camera poses against known cameras
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "host/cli/commands.hpp"
#include "host/colmap/colmap_database.hpp"
#include "host/colmap/colmap_model.hpp"
#include "host/colmap/pose_evaluation.hpp"
#include "host/colmap/two_view_verification.hpp"
#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"
#include "host/common/number_text.hpp"
#include "host/image/robust_init.hpp"
#include "host/rfm/refine_settings.hpp"

namespace lmhls::cli {
namespace {

struct VerifyArgs {
  std::string database;
  int jobs = 0;
  colmap::VerifyOptions options;
  std::string init_method = "magsac", refine_on = "inliers";
  // The kernel's options (refine_settings.hpp) under lmhls refine's defaults but the Cauchy loss; --solver
  // is not offered.
  RefineSettings refine = [] {
    RefineSettings s;
    s.loss = "cauchy";
    return s;
  }();
  bool quiet = false, json = false;
};

int run_verify(VerifyArgs a, const TestSeams& seams) {
  if (a.database.empty()) fail(ExitCode::kUsage, "colmap verify: give --database DB");
  colmap::VerifyOptions& o = a.options;
  o.pair.robust.method = image::parse_init_method(a.init_method);
  if (a.refine_on == "inliers")
    o.pair.refine_set = image::RefineSet::kInliers;
  else if (a.refine_on == "all")
    o.pair.refine_set = image::RefineSet::kAll;
  else
    fail(ExitCode::kUsage, "--refine-on " + a.refine_on + ": unknown (use inliers or all)");
  o.pair.refine = to_options(a.refine);
  if (!(o.pair.robust.threshold_px > 0) || !(o.pair.inlier_threshold_px > 0))
    fail(ExitCode::kUsage, "--ransac-threshold and --inlier-threshold must be positive");
  if (o.min_num_inliers < 8) fail(ExitCode::kUsage, "--min-inliers must be at least 8");

  const auto start = std::chrono::steady_clock::now();
  colmap::Database db(a.database);
  const auto cameras = db.read_cameras();
  const auto images = db.read_images();
  const std::vector<colmap::DbMatches> pairs = db.read_matches(images);
  for (const auto& [id, im] : images)
    if (!cameras.count(im.camera_id))
      fail(ExitCode::kInputMalformed, printable(a.database, 400) + ": image " + std::to_string(id) + " names camera " +
                                          std::to_string(im.camera_id) + ", which does not exist");
  if (!a.quiet)
    std::cerr << "lmhls colmap verify: " << printable(a.database, 400) << ": " << images.size() << " images, " << pairs.size()
              << " matched pairs\n";

  std::vector<colmap::PairVerification> results(pairs.size());
  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex log_mutex;
  std::exception_ptr error;
  auto worker = [&]() {
    for (std::size_t k; (k = next++) < pairs.size();) {
      try {
        const colmap::DbMatches& m = pairs[k];
        const colmap::DbImage& i1 = images.at(m.image_id1);
        const colmap::DbImage& i2 = images.at(m.image_id2);
        results[k] = colmap::verify_pair(cameras.at(i1.camera_id), i1, cameras.at(i2.camera_id), i2, m, o);
        const colmap::PairVerification& r = results[k];
        if (!a.quiet) {
          std::lock_guard<std::mutex> lock(log_mutex);
          std::cerr << "[" << ++finished << "/" << pairs.size() << "] " << printable(i1.name, 400) << " - " << printable(i2.name, 400) << ": "
                    << r.geometry.inliers.size() / 2 << " of " << r.matches << " matches, "
                    << colmap::config_name(r.geometry.config);
          if (!r.note.empty())
            std::cerr << " (" << r.note << ")";
          else
            std::cerr << ", rms " << format_number("%.3f", r.rms_initial_px) << " -> " << format_number("%.3f", r.rms_final_px) << " px";
          std::cerr << ", " << format_number("%.0f", r.ms) << " ms\n";
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(log_mutex);
        if (!error) error = std::current_exception();
        next = pairs.size();
      }
    }
  };
  const int workers = std::max(1, std::min<int>(a.jobs > 0 ? a.jobs : int(std::thread::hardware_concurrency()),
                                                int(std::max<std::size_t>(1, pairs.size()))));
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);  // nothing has been written

  std::vector<std::pair<std::int64_t, colmap::TwoViewGeometry>> rows;
  std::map<int, int> per_config;
  long inliers = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    rows.emplace_back(pairs[k].pair_id, results[k].geometry);
    ++per_config[results[k].geometry.config];
    inliers += static_cast<long>(results[k].geometry.inliers.size() / 2);
  }
  const double verify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  db.write_two_view_geometries(rows, seams.before_colmap_row);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    nlohmann::json j;
    j["database"] = a.database;
    j["images"] = images.size();
    j["pairs"] = pairs.size();
    j["inlier_matches"] = inliers;
    nlohmann::json configs = nlohmann::json::object();
    for (const auto& [c, n] : per_config) configs[colmap::config_name(c)] = n;
    j["configs"] = configs;
    j["verify_time_s"] = verify_s;
    j["total_time_s"] = total_s;
    j["jobs"] = workers;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "lmhls colmap verify: " << printable(a.database, 400) << ": wrote " << rows.size() << " two-view geometries ("
              << inliers << " inlier matches;";
    for (const auto& [c, n] : per_config) std::cout << " " << colmap::config_name(c) << " " << n;
    std::cout << ") in " << format_number("%.2f", total_s) << " s with " << workers << " jobs\n";
  }
  return static_cast<int>(ExitCode::kOk);
}

struct EvaluateArgs {
  std::string model, truth;
};

int run_evaluate(const EvaluateArgs& a) {
  if (a.model.empty() || a.truth.empty()) fail(ExitCode::kUsage, "colmap evaluate: give --model DIR and --truth DIR");
  const colmap::Model model = colmap::read_model(a.model);
  const colmap::PoseErrors e = colmap::evaluate_poses(model, colmap::read_strecha_cameras(a.truth, model));
  std::cout << colmap::pose_errors_json(e).dump() << "\n";
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

CLI::App* add_colmap_command(CLI::App& app, CommandRunner& run, const TestSeams& seams) {
  CLI::App* sub = app.add_subcommand("colmap", "lmhls as stages of a COLMAP pipeline (docs/colmap.md)");
  sub->require_subcommand(1);

  auto v = std::make_shared<VerifyArgs>();
  CLI::App* verify = sub->add_subcommand(
      "verify", "two-view verification of a COLMAP database's raw matches with the RFM kernel: writes "
                "two_view_geometries (one transaction)");
  verify->add_option("--database", v->database, "COLMAP database (after feature extraction and matching)");
  verify->add_option("--jobs", v->jobs, "pairs verified in parallel (0: all cores)")->capture_default_str();
  verify->add_option("--min-inliers", v->options.min_num_inliers, "fewer inliers: empty geometry (COLMAP's default)")
      ->capture_default_str();
  verify->add_option("--init-method", v->init_method, "robust initial F: ransac | lmeds | magsac | accurate")
      ->capture_default_str();
  verify->add_option("--ransac-threshold", v->options.pair.robust.threshold_px, "robust estimator threshold, pixels")
      ->capture_default_str();
  verify->add_option("--confidence", v->options.pair.robust.confidence, "robust estimator confidence")
      ->capture_default_str();
  verify->add_option("--refine-on", v->refine_on, "inliers | all (every match under the robust loss)")
      ->capture_default_str();
  verify->add_option("--inlier-threshold", v->options.pair.inlier_threshold_px,
                     "inliers of the refined F: symmetric epipolar residual below this, pixels")
      ->capture_default_str();
  verify->add_option("--rounds", v->options.pair.rounds, "refine / re-select rounds")->capture_default_str();
  verify->add_option("--draws", v->options.pair.draws,
                     "independent draws of the robust estimator per pair, the best-scoring refined F kept")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  verify->add_option("--arch", v->refine.arch, "kernel architecture: seed | stream")->capture_default_str();
  verify->add_option("--precision", v->refine.precision, "kernel scalar type: double | float")->capture_default_str();
  verify->add_option("--residual", v->refine.residual, "kernel residual: symmetric | sampson")->capture_default_str();
  verify->add_option("--loss", v->refine.loss, "robust loss: none | huber | cauchy")->capture_default_str();
  verify->add_option("--loss-scale", v->refine.loss_scale, "robust loss scale, pixels")->capture_default_str();
  verify->add_option("--max-iterations", v->refine.max_iterations, "LM iteration limit per pair")->capture_default_str();
  verify->add_option("--backend", v->refine.backend,
                     "where the kernel runs: template | csim (the shipped top in C-simulation) | xrt (--xclbin)")
      ->capture_default_str();
  verify->add_option("--xclbin", v->refine.xclbin, "--backend xrt: the FPGA binary holding the RFM top");
  verify->add_flag("--quiet", v->quiet, "no per-pair progress on stderr");
  verify->add_flag("--json", v->json, "print the summary as one JSON object");

  auto ev = std::make_shared<EvaluateArgs>();
  CLI::App* evaluate = sub->add_subcommand(
      "evaluate", "camera centres and rotations of a COLMAP model against Strecha-format .camera files, after a "
                  "similarity alignment of the centres (JSON on stdout)");
  evaluate->add_option("--model", ev->model, "COLMAP model folder (cameras/images/points3D .txt or .bin)");
  evaluate->add_option("--truth", ev->truth, "folder with IMAGE_NAME.camera per image");

  run = [v, ev, verify, evaluate, seams]() {
    if (verify->parsed()) return run_verify(*v, seams);
    if (evaluate->parsed()) return run_evaluate(*ev);
    fail(ExitCode::kUsage, "colmap: give a subcommand (verify, evaluate)");
  };
  return sub;
}

}  // namespace lmhls::cli
