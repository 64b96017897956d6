// Shared pieces of the libFuzzer harnesses (fuzz/harness/*.cpp).
//
// A harness is LLVMFuzzerTestOneInput(data, size): it feeds the bytes to one reader or kernel through the
// same call the CLI makes and checks the properties the documentation promises. A violated property calls
// FUZZ_CHECK's abort(), which libFuzzer reports as a crash (and saves the input); ASan and UBSan report
// memory and undefined-behaviour errors the same way. The same harness sources are also linked with
// replay_main.cpp into plain executables of the normal build, which run the seed corpus and every saved
// regression input (fuzz/regressions/) as ctest cases, with any compiler.
#pragma once

#include <stdlib.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <string>

#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"

namespace lmhls::fuzz {

#define FUZZ_CHECK(cond, ...)                                                           \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "property violated at %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                                \
      std::fprintf(stderr, "\n");                                                       \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)

// A message as the CLI prints it: non-empty, one line safe in a terminal (no controls, C1 or bidirectional
// formatting; valid UTF-8), and it names `name` (the input) as printable() shows it.
inline void check_message(const UserError& e, const std::string& name, std::initializer_list<ExitCode> allowed) {
  const std::string what = e.what();
  bool code_ok = false;
  for (ExitCode c : allowed) code_ok = code_ok || e.code() == c;
  FUZZ_CHECK(code_ok, "unexpected exit code %d: %s", int(e.code()), what.c_str());
  FUZZ_CHECK(!what.empty(), "empty message");
  FUZZ_CHECK(terminal_safe(what), "not safe in a terminal: %s", printable(what, 4000).c_str());
  if (!name.empty()) {
    const std::string shown = printable(name, 400);
    FUZZ_CHECK(what.find(shown) != std::string::npos, "message does not name %s: %s", shown.c_str(), what.c_str());
  }
}

// An in-memory file (memfd) whose content is replaced per input, opened by path like any user file.
class MemFile {
 public:
  MemFile() : fd_(::memfd_create("lmhls_fuzz", 0)) {
    if (fd_ < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  const std::string& set(const std::uint8_t* data, std::size_t size) {
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  int fd_;
  std::string path_;
};

// A private folder, created once per process and removed when the process exits normally (libFuzzer's
// -runs and -max_total_time end with exit(); a crash leaves it, with the artifact, for inspection).
// It is under $TMPDIR if set, else under /dev/shm when that exists: the harnesses rewrite their files for
// every input, and on a disk file system each truncation frees blocks (with the `discard` mount option a
// synchronous discard request: perf showed half of fuzz_colmap_model's time in the kernel waiting for it);
// tmpfs keeps the files in memory.
struct TempFolder {
  std::string path;
  explicit TempFolder(const char* name) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path root = std::getenv("TMPDIR")           ? fs::path(std::getenv("TMPDIR"))
                          : fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm")
                                                             : fs::temp_directory_path();
    std::string pattern = (root / (std::string(name) + "_XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) std::abort();
    path = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
};

// Replaces the file at `path` with `size` bytes (created if absent).
inline void write_file(const std::string& path, const void* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
}

// Reads fixed-size values from the fuzz input, yielding zeros once it is used up.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  std::uint8_t byte() { return n_ ? (--n_, *p_++) : 0; }
  template <class T>
  T raw() {
    T v{};
    const std::size_t k = n_ < sizeof(T) ? n_ : sizeof(T);
    std::memcpy(&v, p_, k);
    p_ += k;
    n_ -= k;
    return v;
  }
  std::size_t left() const { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace lmhls::fuzz
