#include "host/common/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "host/common/errors.hpp"

namespace lmhls {
namespace {

// Length of the valid UTF-8 sequence starting at s[i] (2..4), or 0 (RFC 3629: no overlongs, no
// surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = at(i);
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // range of the second byte
  if (b >= 0xC2 && b <= 0xDF) n = 2;
  else if (b >= 0xE0 && b <= 0xEF) { n = 3; if (b == 0xE0) lo = 0xA0; if (b == 0xED) hi = 0x9F; }
  else if (b >= 0xF0 && b <= 0xF4) { n = 4; if (b == 0xF0) lo = 0x90; if (b == 0xF4) hi = 0x8F; }
  else return 0;
  if (i + n > s.size()) return 0;
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string printable(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const unsigned char b = static_cast<unsigned char>(text[i]);
    if (b >= 0x80) {
      if (const std::size_t n = utf8_sequence(text, i)) {
        out.append(text.substr(i, n));
        i += n;
        continue;
      }
    } else if (b >= 0x20 && b != 0x7F) {
      if (b == '\\') out += '\\';
      out += static_cast<char>(b);
      ++i;
      continue;
    }
    if (b == '\n') out += "\\n";
    else if (b == '\t') out += "\\t";
    else if (b == '\r') out += "\\r";
    else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", b);
      out += hex;
    }
    ++i;
  }
  return out;
}

void check_input_path(const std::string& path, const std::string& what) {
  const std::string name = printable(path, 400);
  if (path.empty()) fail(ExitCode::kInputMissing, "empty path given for the " + what);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) fail(ExitCode::kInputMissing, name + ": cannot open " + what + ": no such file");
    fail(ExitCode::kInputMissing, name + ": cannot open " + what + " (" + std::strerror(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) fail(ExitCode::kInputMissing, name + ": is a directory (expected the " + what + ")");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) fail(ExitCode::kInputMissing, name + ": cannot open " + what + " for reading");
}

std::string read_input_file(const std::string& path, const std::string& what) {
  check_input_path(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ExitCode::kInputMissing, printable(path, 400) + ": cannot open " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(ExitCode::kInputMissing, printable(path, 400) + ": read error");
  return ss.str();
}

}  // namespace lmhls
