// Image options of `lmhls refine`, registered on the same subcommand as the match-file path of the
// RFM core: `lmhls refine IMG1 IMG2 [options]` and `lmhls refine --pairs LIST [--jobs N]`.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "host/image/pair_pipeline.hpp"

namespace lmhls::image {

struct ImageCliOptions {
  std::vector<std::string> images;  // positional IMG1 IMG2
  std::string pairs;                // --pairs LIST
  int jobs = 0;                     // --jobs (0: all cores)
  PairOptions pair;
  std::string init_method = "magsac", refine_on = "inliers";
  std::string matches_out, draw;
  int draw_lines = 12;
  bool no_rootsift = false;
  // The command line the options are registered on (with the core's, refine_settings.hpp), to tell whether
  // --residual, --loss and --loss-scale were given: the image path's defaults are its own
  // (PairOptions::refine), not the match-file path's (re-selected inliers include a tail that a robust loss
  // should down-weight).
  const CLI::App* app = nullptr;
};


// Registers the positional images and the image options on `refine`.
void add_image_options(CLI::App* refine, ImageCliOptions& options);

// True when the command line asks for the image path (images or --pairs given).
bool image_mode(const ImageCliOptions& options);

// The PairOptions a parsed command line asks for: the core's options under the image path's defaults,
// the named init method and refinement set, each value checked. Throws UserError(kUsage) with the CLI's
// message. Also used by the Python module, so both take the same options the same way.
PairOptions resolve_pair_options(ImageCliOptions options, const RefineOptions& core);

// Runs the image path with the core's options already parsed by the refine command. `json`: --json;
// `f_out`: --out. Returns the exit code; throws UserError for bad input of a single pair.
int run_image_command(ImageCliOptions options, const RefineOptions& core, bool json, const std::string& f_out);

}  // namespace lmhls::image
