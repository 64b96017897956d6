// Input files as the host reads them, and input text as its messages echo it.
//
// Every reader that quotes a token or a path of the user's input in an error message passes it through
// printable() (host/common/terminal_text.hpp), so a binary file named by mistake gives one readable line
// instead of raw bytes in the terminal (or invalid UTF-8 in a JSON line). check_input_path() gives the
// classes of a bad path their own message: missing, a directory, not readable.
#pragma once

#include <string>

#include "host/common/terminal_text.hpp"

namespace lmhls {

// Fails with UserError(kInputMissing) naming `path` if it does not exist ("cannot open <what>: no such
// file"), is a directory ("is a directory (expected the <what>)") or cannot be opened for reading. `what`
// names the expected content ("match file", "BAL file", "image").
void check_input_path(const std::string& path, const std::string& what);

// check_input_path, then the whole content of `path`. A read error fails with kInputMissing.
std::string read_input_file(const std::string& path, const std::string& what);

}  // namespace lmhls
