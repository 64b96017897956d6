// Input files as the host reads them, and input text as its messages echo it.
//
// Every reader that quotes a token or a path of the user's input in an error message passes it through
// printable(), so a binary file named by mistake gives one readable line instead of raw bytes in the
// terminal (or invalid UTF-8 in a JSON line). check_input_path() gives the classes of a bad path their own
// message: missing, a directory, not readable.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace lmhls {

// `text` with every byte that is not printable escaped: control bytes and DEL as \xNN (\t, \n, \r as
// such), bytes >= 0x80 kept only where they form valid UTF-8, a backslash doubled. A result reaching
// `max_chars` bytes is cut there (at a character boundary) and ends in "...". The result is printable ASCII or valid UTF-8,
// so it is safe in a terminal line and in JSON.
std::string printable(std::string_view text, std::size_t max_chars = 80);

// Fails with UserError(kInputMissing) naming `path` if it does not exist ("cannot open <what>: no such
// file"), is a directory ("is a directory (expected the <what>)") or cannot be opened for reading. `what`
// names the expected content ("match file", "BAL file", "image").
void check_input_path(const std::string& path, const std::string& what);

// check_input_path, then the whole content of `path`. A read error fails with kInputMissing.
std::string read_input_file(const std::string& path, const std::string& what);

}  // namespace lmhls
