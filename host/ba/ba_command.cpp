// `lmhls ba`: bundle adjustment of a BAL problem with the SBA kernels in C-simulation.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/sba_cycle_model.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/ba_settings.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/cli/commands.hpp"
#include "host/colmap/colmap_ba.hpp"
#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"
#include "host/common/number_text.hpp"

namespace lmhls::cli {
namespace {

struct BaArgs {
  std::string problem, out;
  ba::BaSettings settings;  // the adjustment's options, checked by ba::to_options
  bool json = false, quiet = false;
};

int run_ba(const BaArgs& a) {
  if (a.problem.empty()) fail(ExitCode::kUsage, "ba: missing the BAL problem file (lmhls ba PROBLEM.bal)");
  const ba::BaSettings& set = a.settings;
  ba::BaOptions opt = ba::to_options(set);  // usage errors before reading the file
  if (!a.out.empty()) check_output_writable(a.out);
  const ba::BalProblem problem = ba::read_bal(a.problem);

  std::ostream& log = a.json ? std::cerr : std::cout;
  if (!a.quiet) {
    log << "lmhls ba: " << a.problem << ": " << problem.num_cameras << " cameras, " << problem.num_points
        << " points, " << problem.num_observations << " observations; solver " << set.solver << ", " << set.precision
        << (set.loss != "none" ? ", " + set.loss + " loss (scale " + format_number("%g", set.loss_scale) + " px)" : std::string())
        << "\n";
    log << "iter      cost      cost_change   |gradient|    |step|   tr_ratio  tr_radius     mu      iter_time  "
           "total_time\n";
  }
  ba::IterationCallback cb;
  if (!a.quiet)
    opt.on_solver = [&](const std::string& name, const std::string& why) {
      log << "reduced solve: " << name << " (" << why << ")\n" << std::flush;
    };
  if (!a.quiet)
    cb = [&](const ba::IterationRecord& r) {
      log << format_number("%4.0f", r.iteration) << format_number(" % .6e", r.cost) << format_number("  % .2e", r.cost_change)
          << format_number("  % .2e", r.gradient_max) << format_number("  % .2e", r.step_norm) << format_number("  % .2e", r.rho)
          << format_number("  % .2e", r.radius) << format_number("  % .2e", 1.0 / r.radius) << format_number("  % .2e", r.iteration_time_s) << format_number("  % .2e", r.total_time_s)
          << (r.linear_iterations > 0 ? format_number("  cg %.0f", r.linear_iterations) : "")
          << ba::rejection_note(r) << "\n"
          << std::flush;
    };
  const ba::BaResult r = ba::bundle_adjust(problem, opt, cb);
  if (!a.out.empty() && r.status != ba::BaStatus::kNonFinite) ba::write_bal(a.out, r.refined);
  const double per_it = r.iterations > 0 ? (r.time_s - r.setup_time_s) / r.iterations : 0.0;
  if (a.json) {
    nlohmann::json j = ba::summary_json(r, problem, set, ba::SummaryFields::kFull);
    j["problem"] = a.problem;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << "status: " << ba::status_name(r.status) << "\n"
              << "initial cost: " << format_number("%.6e", r.initial_cost) << "\n"
              << "final cost: " << format_number("%.6e", r.final_cost) << "\n"
              << "solver: " << r.solver << " (" << r.solver_reason << ")"
              << (r.linear_iterations > 0 ? ", " + std::to_string(r.linear_iterations) + " CG iterations" : "")
              << "\n"
              << "iterations: " << r.iterations << " (" << r.successful << " successful)\n"
              << "time: " << format_number("%.3f", r.time_s) << " s (setup " << format_number("%.3f", r.setup_time_s) << " s, "
              << format_number("%.4f", per_it) << " s per iteration)\n"
              << "peak memory: " << format_number("%.1f", r.peak_rss_mb) << " MB (peak resident set)\n"
              << "hw model per iteration on the " << r.part.board << " at " << r.clock_mhz << " MHz:";
    for (const auto& s : r.hw_model) std::cout << " " << s.step << "=" << s.cycles;
    std::cout << " cycles; S-tile engine MAC utilisation " << format_number("%.3f", r.mac_utilisation) << "\n"
              << "hw model fit: " << ba::part_fit_line(r) << "\n";
    const ba::ModeledRun run = ba::modeled_run(r);
    std::cout << "hw model of this run on the " << r.part.board << ": " << run.steps << " steps (" << run.accepted
              << " accepted), ";
    if (ba::model_fits_part(r))
      std::cout << format_number("%.1f", run.ms) << " ms on the shipped design"
                << (run.converged ? ", the time to the solution" : ", not converged: not a time to the solution") << "\n";
    else
      std::cout << "no time: the design does not fit the part (hw model fit)\n";
  }
  if (!r.precision_warning.empty())
    std::cerr << "lmhls: " << printable(a.problem, 400) << ": warning: " << r.precision_warning << "\n";
  if (r.status == ba::BaStatus::kNonFinite) fail(ExitCode::kKernelFailure, printable(a.problem, 400) + ": " +
                                                      r.non_finite_reason + "; nothing adjusted" +
                                                      (a.out.empty() ? "" : ", " + printable(a.out, 400) + " not written"));
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

CLI::App* add_ba_command(CLI::App& app, CommandRunner& run) {
  auto args = std::make_shared<BaArgs>();
  CLI::App* sub = app.add_subcommand("ba", "Bundle adjustment of a BAL problem (SBA kernels, C-simulation)");
  // Checked in run_ba rather than with ->required(), so a missing file name exits with kUsage (2).
  sub->add_option("problem", args->problem, "BAL problem file");
  sub->add_option("--out", args->out, "write the refined problem as BAL");
  sub->add_option("--max-iterations", args->settings.max_iterations, "LM iteration limit (default 50)");
  sub->add_option("--solver", args->settings.solver,
                  "reduced camera system: dense | sparse (CHOLMOD) | pcg | matrix-free (PCG without forming S) | auto "
                  "(default) | kernel (the HLS Cholesky)");
  sub->add_option("--pcg-tolerance", args->settings.pcg_tolerance,
                  "pcg: forcing tolerance on the relative residual |e - S da| / |e| (default 1e-3)");
  sub->add_option("--pcg-model-tolerance", args->settings.pcg_model_tolerance,
                  "pcg: also stop when i (Q_i-1 - Q_i) / |Q_i| <= ETA (Ceres's truncated-Newton test, default 0.1; 0 = off)");
  sub->add_option("--pcg-max-iterations", args->settings.pcg_max_iterations, "pcg: CG iterations per step (default 500)");
  sub->add_option("--precision", args->settings.precision, "kernel precision: double (default) | float");
  sub->add_option("--jacobian", args->settings.jacobian, "analytic (default) | fd (central differences)");
  sub->add_option("--loss", args->settings.loss,
                  "robust loss: none (default, least squares) | huber | cauchy (as Ceres's loss functions)");
  sub->add_option("--loss-scale", args->settings.loss_scale, "robust loss scale a, pixels (default 1)");
  sub->add_option("--threads", args->settings.threads,
                  "threads for the Jacobian, normal blocks, S tiles, PCG products and back substitution "
                  "(default 0: every hardware thread; the result is the same for every count)");
  sub->add_option("--backend", args->settings.backend,
                  "where U, W, eps_a, V and eps_b, V*^-1, Y, the S tiles, e and the back substitution are "
                  "computed: template (default) | csim (the shipped SBA tops in C-simulation, as many calls "
                  "as the problem needs) | xrt (those tops on a board, --xclbin)");
  sub->add_option("--xclbin", args->settings.xclbin, "--backend xrt: the FPGA binary holding the SBA tops");
  sub->add_option("--part", args->settings.part,
                  "the board hw_model prices (its memory, DSP48/BRAM/URAM budgets and host link) and the tops run "
                  "on: kc705 (default, the seed's board) | u55c (Alveo U55C, HBM)");
  sub->add_flag("--json", args->json, "print the result as JSON on stdout (log goes to stderr)");
  sub->add_flag("--quiet", args->quiet, "no per-iteration log");
  // COLMAP sparse models (host/colmap/colmap_ba.hpp).
  auto colmap_model = std::make_shared<std::string>();
  sub->add_option("--colmap-model", *colmap_model,
                  "adjust a COLMAP model folder (.bin or .txt) instead of a BAL file; --out is a new model folder");
  auto refine = std::make_shared<colmap::ColmapRefine>();
  CLI::Option* refine_options[4] = {
      sub->add_option("--refine-focal-length", refine->focal_length,
                      "--colmap-model: refine each camera's focal length, one per camera shared by its images "
                      "(1, default) or hold it (0)"),
      sub->add_option("--refine-extra-params", refine->extra_params,
                      "--colmap-model: refine the radial terms the camera's model has (1, default) or hold them (0)"),
      sub->add_option("--refine-principal-point", refine->principal_point,
                      "--colmap-model: 0 (default, as COLMAP's); the principal point is always held"),
      sub->add_option("--refine-extrinsics", refine->extrinsics,
                      "--colmap-model: refine every image's pose (1, default) or hold all poses (0)")};
  run = [args, colmap_model, refine, refine_options] {
    if (!colmap_model->empty())
      return colmap::run_colmap_ba(
          {*colmap_model, args->problem, args->out, args->settings, args->json, args->quiet, *refine});
    for (const CLI::Option* o : refine_options)
      if (o->count() > 0) fail(ExitCode::kUsage, "ba: " + o->get_name() + " applies to --colmap-model only");
    return run_ba(*args);
  };
  return sub;
}

}  // namespace lmhls::cli
