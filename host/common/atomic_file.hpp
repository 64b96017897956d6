// Writes an output file all at once: content goes to a temporary file in the same directory, which is
// renamed over the target only when complete, so a failed run never leaves a half-written file.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace lmhls {

// Calls write(stream) on a temporary file next to `path`, then renames it to `path`.
// Throws UserError(kOutputUnwritable) naming `path` if the directory is not writable or writing fails.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Checks up front that `path` could be created (its directory exists and is writable), so a long run
// fails before it starts rather than at the end.
void check_output_writable(const std::string& path);

}  // namespace lmhls
