#include "host/common/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "host/common/errors.hpp"

namespace lmhls {
namespace fs = std::filesystem;

static fs::path parent_of(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void check_output_writable(const std::string& path) {
  if (path.empty()) fail(ExitCode::kOutputUnwritable, "output path is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(ExitCode::kOutputUnwritable, path + ": is a directory");
  const fs::path dir = parent_of(path);
  if (!fs::is_directory(dir, ec))
    fail(ExitCode::kOutputUnwritable, path + ": directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    fail(ExitCode::kOutputUnwritable, path + ": directory " + dir.string() + " is not writable");
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  check_output_writable(path);
  const fs::path target(path);
  const fs::path temp = parent_of(path) / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) fail(ExitCode::kOutputUnwritable, path + ": cannot create " + temp.string());
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(temp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(temp.c_str());
      fail(ExitCode::kOutputUnwritable, path + ": write failed");
    }
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    fail(ExitCode::kOutputUnwritable, path + ": " + why);
  }
}

}  // namespace lmhls
