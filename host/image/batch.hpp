// Batch mode of `lmhls refine --pairs LIST`: one `IMG1 IMG2` per line (`#` comments and blank lines allowed;
// relative paths are taken relative to the list file's folder), N worker threads, one JSON line per pair on
// `out` in list order, a progress bar on `progress`. A failing pair prints {"error", "exit_code"} and the
// batch goes on.
#pragma once

#include <ostream>
#include <string>

#include "host/image/pair_pipeline.hpp"

namespace lmhls::image {

// Returns kOk when every pair succeeded, kPartialBatch otherwise. Throws UserError when LIST itself is
// missing (kInputMissing) or holds no pair (kInputMalformed). jobs <= 0: all hardware threads.
int run_batch(const std::string& list, int jobs, const PairOptions& options, std::ostream& out, std::ostream& progress);

}  // namespace lmhls::image
