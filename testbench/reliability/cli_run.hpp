// Runs the built lmhls binary with stdout, stderr and the exit code captured, in a private temporary
// directory that the caller owns (testbench/common/temp_dir.hpp).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "host/common/terminal_text.hpp"
#include "testbench/common/temp_dir.hpp"

namespace lmhls::test {

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string lmhls_binary() { return std::string(LMHLS_BINARY_DIR) + "/host/lmhls"; }

inline CliResult run_cli(const std::string& args, const TempDir& dir) {
  const std::string out = dir / ".stdout", err = dir / ".stderr";
  const int status = std::system((lmhls_binary() + " " + args + " >" + out + " 2>" + err).c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

// True when every line of `s` is safe in a terminal (host/common/terminal_text.hpp: no controls, no C1,
// no bidirectional formatting, valid UTF-8).
inline bool terminal_safe(const std::string& s) {
  std::istringstream lines(s);
  for (std::string line; std::getline(lines, line);)
    if (!lmhls::terminal_safe(line)) return false;
  return true;
}

}  // namespace lmhls::test
