// Helpers of the COLMAP tests: per-process temporary folders, running commands, reading files.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lmhls::colmap::testing {

inline std::string lmhls_binary() {
  const char* env = std::getenv("LMHLS_BINARY");
  return env ? env : std::string(LMHLS_BINARY_DIR) + "/host/lmhls";
}

// A fresh folder per process (ctest runs test cases as parallel processes).
inline std::string temp_dir(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::path(::testing::TempDir()) / ("lmhls_colmap_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct CmdResult {
  int code;
  std::string out, err;
};

// Runs `cmd` through the shell, stdout and stderr captured in files of `dir`.
inline CmdResult run(const std::string& cmd, const std::string& dir) {
  const std::string out = dir + "/.stdout", err = dir + "/.stderr";
  const int status = std::system((cmd + " >" + out + " 2>" + err).c_str());
  CmdResult r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace lmhls::colmap::testing
