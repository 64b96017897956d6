// Errors the host reports to the user: one line naming the input and the problem, and an exit code per
// class of failure so scripts can tell them apart.
#pragma once

#include <stdexcept>
#include <string>

#include "host/common/terminal_text.hpp"

namespace lmhls {

enum class ExitCode : int {
  kOk = 0,
  kKernelFailure = 1,     // the kernel ran but did not produce a usable result
  kUsage = 2,             // bad command line (CLI11 also uses 2 for its own parse errors)
  kInputMissing = 3,      // a named input file does not exist or cannot be opened
  kInputMalformed = 4,    // the file exists but its content is not valid
  kTooFewData = 5,        // fewer matches/inliers/features than the problem needs
  kDegenerate = 6,        // the data cannot determine the model (collinear, planar)
  kOutputUnwritable = 7,  // an output path cannot be written
  kPartialBatch = 8,      // batch mode: at least one item failed
  kImageUnusable = 9,     // an image decodes but is too small or has too few features to match
  kIdenticalInputs = 10,  // the two input images are the same picture: no epipolar geometry
  kDeviceUnavailable = 11,  // the chosen backend cannot run it: no runtime, device, xclbin, kernel or top
};

// An error with the exit code it maps to. `what()` is the complete one-line message, safe in a terminal:
// the readers quote user text through printable(), and terminal_line() guards the whole message.
class UserError : public std::runtime_error {
 public:
  UserError(ExitCode code, const std::string& message) : std::runtime_error(terminal_line(message)), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

[[noreturn]] void fail(ExitCode code, const std::string& message);

}  // namespace lmhls
