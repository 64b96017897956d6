// The core options of `lmhls refine` as users write them (the CLI's flag values), their registration on a
// command line and their one check.
//
// `lmhls refine --matches FILE`, `lmhls refine IMG1 IMG2` / `--pairs LIST`, and Python's
// lmhls.refine_fundamental, lmhls.refine_images and lmhls.batch all turn these options into RefineOptions
// through to_options, so every front end accepts the same values and refuses a bad one with the same line
// (naming the CLI flag). The value ranges (--max-iterations, --loss-scale) are checked by
// refine_fundamental, which every refinement goes through.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "host/rfm/refine.hpp"

namespace lmhls {

struct RefineSettings {
  std::string arch = "stream";         // seed | stream
  std::string precision = "double";    // double | float
  std::string residual = "symmetric";  // symmetric | sampson
  std::string loss = "none";           // none | huber | cauchy
  double loss_scale = RefineOptions().loss_scale_px;  // pixels
  std::string solver = "ldlt";         // ldlt | row-reduction
  int max_iterations = RefineOptions().max_iterations;
  std::string backend = "template";  // template | csim | xrt (host/device/backend.hpp)
  std::string xclbin;                // --backend xrt: the FPGA binary
  unsigned device = 0;               // --backend xrt: the device index
  std::string part = "kc705";        // kc705 | u55c: the board hw_model prices (host/device/part.hpp)
};

// Registers --arch, --precision, --residual, --loss, --loss-scale, --solver, --max-iterations, --backend,
// --xclbin, --device and --part on `app`, writing into `s`.
void add_refine_options(CLI::App& app, RefineSettings& s);

// The options of `s`, or UserError(kUsage) naming the first bad flag and its value (the parse_* below).
// Checks nothing but the options, so a caller can refuse bad usage before reading any input.
RefineOptions to_options(const RefineSettings& s);

// One option value as the CLI spells it; anything else is UserError(kUsage) naming the flag and the values
// it takes ("--arch: 'x' is not one of seed, stream").
RfmArch parse_arch(const std::string& s);
Precision parse_precision(const std::string& s);
RobustLoss parse_loss(const std::string& s);
RfmResidual parse_residual(const std::string& s);
LmSolver parse_solver(const std::string& s);
// The CLI's spelling of a value ("cauchy", "sampson").
const char* loss_name(RobustLoss loss);
const char* residual_name(RfmResidual residual);

}  // namespace lmhls
