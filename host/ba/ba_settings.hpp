// The options of `lmhls ba` as users write them (the CLI's flag values), and their one check.
//
// `lmhls ba PROBLEM.bal`, `lmhls ba --colmap-model DIR` and Python's lmhls.bundle_adjust all turn their
// options into BaOptions through to_options, so every front end accepts the same values and refuses a bad
// one with the same line (naming the CLI flag). Defaults are BaOptions' own.
#pragma once

#include <string>

#include "host/ba/bundle_adjuster.hpp"

namespace lmhls::ba {

struct BaSettings {
  int max_iterations = BaOptions().max_iterations;
  std::string solver = "auto";        // dense | sparse | pcg | auto | kernel
  std::string precision = "double";   // double | float
  std::string jacobian = "analytic";  // analytic | fd
  std::string loss = "none";          // none | huber | cauchy
  double loss_scale = BaOptions().loss_scale;  // pixels
  double pcg_tolerance = PcgSettings().tolerance;
  int pcg_max_iterations = PcgSettings().max_iterations;
  double pcg_model_tolerance = PcgSettings().model_tolerance;
  std::string backend = "template";  // template | csim | xrt: where the SBA steps with shipped tops run
  std::string xclbin;                // --backend xrt
  std::string part = "kc705";        // kc705 | u55c: the board the hardware model prices and the tops run on
  int threads = BaOptions().threads;  // 0 = every hardware thread
};

// The options of `s`, or UserError(kUsage) naming the first bad flag and its value. Checks nothing but the
// options, so a caller can refuse bad usage before reading any input.
BaOptions to_options(const BaSettings& s);

}  // namespace lmhls::ba
