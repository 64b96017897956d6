#include "host/common/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "host/common/errors.hpp"

namespace lmhls {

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
