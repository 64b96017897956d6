// `lmhls refine`: refine a fundamental matrix with the RFM kernel (C-simulation).
//   lmhls refine --matches FILE [--init FILE] [--precision double|float] [--arch seed|stream] ... [--json]
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "host/cli/commands.hpp"
#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"
#include "host/image/image_command.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/refine_settings.hpp"

namespace lmhls::cli {
namespace {

struct RefineArgs {
  std::string matches_path, init_path, out_path;
  RefineSettings settings;  // the core's options, checked by to_options
  bool json = false;
};

void print_human(std::ostream& out, const RefineResult& r, const std::string& source) {
  out << "lmhls refine: " << source << "\n";
  out << "  matches        " << r.matches << "\n";
  out << "  kernel         arch=" << r.arch << " precision=" << r.precision << "  status=" << r.status << "\n";
  out << "  iterations     " << r.iterations << " (case 1: " << r.case1 << ", case 2: " << r.case2 << ")\n";
  out << std::fixed << std::setprecision(4);
  out << "  RMS residual   " << r.rms_initial_px << " px -> " << r.rms_final_px << " px (" << residual_name(r.residual)
      << ")\n";
  out << "  objective      " << r.objective_initial << " -> " << r.objective_final << " px^2 ("
      << objective_description(r) << ", what the LM minimised)\n";
  out << std::setprecision(3);
  out << "  hw model       " << r.hw_model.cycles << " cycles = " << r.hw_model.latency_ms << " ms at "
      << r.hw_model.clock_mhz << " MHz, ~" << r.hw_model.dsp_estimate << " DSP\n";
  out << "  device         " << device_summary(r.hw_model, r.matches) << "\n";
  out << std::scientific << std::setprecision(9) << "  F =\n";
  for (int row = 0; row < 3; ++row)
    out << "    " << std::setw(17) << r.F(row, 0) << " " << std::setw(17) << r.F(row, 1) << " " << std::setw(17)
        << r.F(row, 2) << "\n";
}

void write_matrix(std::ostream& out, const Eigen::Matrix3d& F) {
  out << std::setprecision(17);
  for (int row = 0; row < 3; ++row) out << F(row, 0) << " " << F(row, 1) << " " << F(row, 2) << "\n";
}

// Runs `step`, prefixing the message of a UserError it throws with `name` (the match file), so every
// message of the estimators and the kernel wrapper (Hartley normalisation, 8-point, kernel status) names
// the input it is about.
template <class Step>
auto naming_input(const std::string& name, Step&& step) -> decltype(step()) {
  try {
    return step();
  } catch (const UserError& e) {
    const std::string what = e.what();
    // A bad option (exit 2) is about the command line, not the match file.
    if (e.code() == ExitCode::kUsage || what.rfind(name + ":", 0) == 0) throw;
    throw UserError(e.code(), name + ": " + what);
  }
}

int run_refine(const RefineArgs& args) {
  const RefineOptions options = to_options(args.settings);
  if (!args.out_path.empty()) check_output_writable(args.out_path);
  if (args.matches_path.empty()) fail(ExitCode::kUsage, "refine: give --matches FILE (or two images)");
  const std::vector<Match> matches = read_matches_file(args.matches_path);
  if (matches.size() < 8)
    fail(ExitCode::kTooFewData, printable(args.matches_path, 400) + ": " + std::to_string(matches.size()) +
                                    " matches, at least 8 are needed");
  const std::string name = printable(args.matches_path, 400);
  const Eigen::Matrix3d F_init = args.init_path.empty()
                                     ? naming_input(name, [&] { return eight_point_fundamental(matches); })
                                     : read_matrix_file(args.init_path);
  const RefineResult result = naming_input(name, [&] { return refine_fundamental(matches, F_init, options); });
  const bool usable = result.status == "converged" || result.status == "max_iterations";
  if (!args.out_path.empty() && usable)
    write_file_atomically(args.out_path, [&](std::ostream& out) { write_matrix(out, result.F); });
  if (args.json) {
    nlohmann::json j = to_json(result);
    j["input"] = args.matches_path;
    j["init"] = args.init_path.empty() ? "eight_point" : args.init_path;
    // A path need not be valid UTF-8: invalid bytes become U+FFFD rather than an exception.
    std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    print_human(std::cout, result, args.matches_path);
  }
  if (!usable)
    fail(ExitCode::kKernelFailure, name + ": the kernel stopped with status " + result.status +
                                       " after " + std::to_string(result.iterations) + " iterations; F is not refined" +
                                       (args.out_path.empty() ? "" : ", " + args.out_path + " not written"));
  return 0;
}

}  // namespace

CLI::App* add_refine_command(CLI::App& app, CommandRunner& run) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* sub = app.add_subcommand("refine", "Refine a fundamental matrix with the RFM LM kernel (C-simulation)");
  sub->add_option("--matches", args->matches_path, "Match file: one 'x1 y1 x2 y2' per line (pixels), # comments");
  sub->add_option("--init", args->init_path, "Initial F: 9 numbers, row-major (default: normalised 8-point)");
  add_refine_options(*sub, args->settings);
  sub->add_option("--out", args->out_path, "Write the refined F (row-major, 3 lines) to this file");
  sub->add_flag("--json", args->json, "Print one JSON object instead of the report");
  // Image path: `lmhls refine IMG1 IMG2 ...` or `--pairs LIST`; host/image/image_command.cpp.
  auto image = std::make_shared<lmhls::image::ImageCliOptions>();
  lmhls::image::add_image_options(sub, *image);
  run = [args, image]() {
    if (!lmhls::image::image_mode(*image)) return run_refine(*args);
    if (!args->matches_path.empty() || !args->init_path.empty())
      fail(ExitCode::kUsage, "refine: give either --matches FILE [--init F] or images, not both");
    return lmhls::image::run_image_command(*image, to_options(args->settings), args->json, args->out_path);
  };
  return sub;
}

}  // namespace lmhls::cli
