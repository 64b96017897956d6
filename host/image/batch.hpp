// Batch mode of `lmhls refine --pairs LIST`: one `IMG1 IMG2` per line (`#` comments and blank lines allowed;
// relative paths are taken relative to the list file's folder), N worker threads, one JSON line per pair on
// `out` in list order, a progress bar on `progress`. A failing pair prints {"error", "exit_code"} and the
// batch goes on.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "host/image/pair_pipeline.hpp"

namespace lmhls::image {

// One listed pair: its line number in LIST and its image paths, or parse_error (the whole message, naming
// LIST and the line) for a line that does not hold two paths.
struct PairListItem {
  int line = 0;
  std::string image1, image2, parse_error;
};

// The pairs of LIST in order. Throws UserError when LIST itself is missing (kInputMissing) or holds no pair
// (kInputMalformed). Also the reader of Python's lmhls.batch.
std::vector<PairListItem> read_pair_list(const std::string& list);

// Returns kOk when every pair succeeded, kPartialBatch otherwise. Throws UserError when LIST itself is
// missing (kInputMissing) or holds no pair (kInputMalformed). jobs <= 0: all hardware threads.
int run_batch(const std::string& list, int jobs, const PairOptions& options, std::ostream& out, std::ostream& progress);

}  // namespace lmhls::image
