// Shared pieces of the vendor-style C-simulation testbenches (testbench/handoff/tb_<top>.cpp).
//
// These testbenches are plain `main` programs, as Vitis HLS csim_design / cosim_design expect: they read
// golden inputs and outputs from data/golden/<top>/ (directory given as argv[1]), call the top once,
// compare, print one PASS/FAIL line per check and return 0 only if every check passed. They depend on
// the C++ standard library only, so the same file runs here under ctest and there under the vendor tool.
//
// Heap check: built by CMake with LMHLS_COUNT_ALLOCATIONS=1 and linked with the allocation counter of
// testbench/common/, the call of the top must perform zero heap allocations. In a vendor flow the
// counter is not linked (it replaces malloc, which a simulator may not like) and the check says so.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#if defined(LMHLS_COUNT_ALLOCATIONS) && LMHLS_COUNT_ALLOCATIONS
#include "testbench/common/alloc_counter.hpp"
#endif

namespace lmhls {
namespace handoff {

// A golden file: lines "name count v_1 ... v_count" (numbers may continue over several lines), '#'
// comments. Values are written with 17 significant digits, so doubles round-trip exactly.
class GoldenFile {
 public:
  bool load(const std::string& path) {
    path_ = path;
    std::ifstream in(path);
    if (!in) return fail("cannot open " + path);
    std::string text, line;
    while (std::getline(in, line)) {
      const std::size_t hash = line.find('#');
      text += (hash == std::string::npos ? line : line.substr(0, hash)) + "\n";
    }
    std::istringstream tokens(text);
    std::string name;
    while (tokens >> name) {
      long count = -1;
      if (!(tokens >> count) || count < 0 || count > 100000000L)
        return fail(path + ": entry '" + name + "' has no valid element count");
      std::vector<double> values;
      values.reserve(static_cast<std::size_t>(count < 1000000 ? count : 1000000));
      for (long k = 0; k < count; ++k) {
        double v = 0;
        if (!(tokens >> v)) return fail(path + ": entry '" + name + "' ends after " + std::to_string(k) + " values");
        values.push_back(v);
      }
      entries_[name] = values;
    }
    return true;
  }

  // The entry `name`, which must have exactly `count` values (count < 0: any number).
  const std::vector<double>* get(const std::string& name, long count = -1) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
      std::printf("golden: %s: entry '%s' missing\n", path_.c_str(), name.c_str());
      return nullptr;
    }
    if (count >= 0 && static_cast<long>(it->second.size()) != count) {
      std::printf("golden: %s: entry '%s' has %zu values, %ld expected\n", path_.c_str(), name.c_str(),
                  it->second.size(), count);
      return nullptr;
    }
    return &it->second;
  }

  bool scalar(const std::string& name, double& out) const {
    const std::vector<double>* v = get(name, 1);
    if (!v) return false;
    out = (*v)[0];
    return true;
  }

 private:
  bool fail(const std::string& msg) {
    std::printf("golden: %s\n", msg.c_str());
    return false;
  }
  std::string path_;
  std::map<std::string, std::vector<double>> entries_;
};

// Counts PASS/FAIL lines; exit_code() is 0 only if at least one check ran and none failed.
class Verdict {
 public:
  explicit Verdict(const char* top) : top_(top) {}
  void check(bool ok, const char* what, const std::string& detail) {
    std::printf("%s: %s: %s (%s)\n", top_, ok ? "PASS" : "FAIL", what, detail.c_str());
    ++checks_;
    if (!ok) ++failures_;
  }
  int exit_code() const {
    const bool pass = checks_ > 0 && failures_ == 0;
    std::printf("%s: %s (%d checks, %d failed)\n", top_, pass ? "PASSED" : "FAILED", checks_, failures_);
    return pass ? 0 : 1;
  }

 private:
  const char* top_;
  int checks_ = 0;
  int failures_ = 0;
};

inline std::string fmt(const char* format, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// Heap allocations between construction and stop() (0 if counting is not compiled in; counted() tells
// which). Use it around a DIRECT call of the top in main: co-simulation replaces direct calls of the top
// by the RTL wrapper, not calls through a pointer or inside a lambda.
class HeapCheck {
 public:
#if defined(LMHLS_COUNT_ALLOCATIONS) && LMHLS_COUNT_ALLOCATIONS
  HeapCheck() : start_(lmhls::test::allocation_count()) {}
  void stop() { count_ = lmhls::test::allocation_count() - start_; }
  bool counted() const { return true; }
#else
  HeapCheck() {}
  void stop() {}
  bool counted() const { return false; }
#endif
  std::size_t allocations() const { return count_; }

 private:
  std::size_t start_ = 0;
  std::size_t count_ = 0;
};

// Heap allocations made while `call` runs (0 if counting is not compiled in); `counted` tells which.
// Kept for callers not yet converted to HeapCheck (a call inside a lambda is not a direct call).

template <class Call>
inline std::size_t allocations_during(Call&& call, bool& counted) {
#if defined(LMHLS_COUNT_ALLOCATIONS) && LMHLS_COUNT_ALLOCATIONS
  lmhls::test::AllocationScope scope;
  call();
  counted = true;
  return scope.count();
#else
  call();
  counted = false;
  return 0;
#endif
}

inline void check_no_heap(Verdict& verdict, std::size_t allocations, bool counted) {
  if (counted) {
    verdict.check(allocations == 0, "no heap allocation during the top call",
                  std::to_string(allocations) + " allocation(s) counted");
  } else {
    std::printf("note: heap allocations are not counted in this build (LMHLS_COUNT_ALLOCATIONS unset)\n");
  }
}

inline void check_no_heap(Verdict& verdict, const HeapCheck& heap) {
  check_no_heap(verdict, heap.allocations(), heap.counted());
}

// Golden directory: argv[1], else the one compiled in (LMHLS_GOLDEN_DIR), else data/golden/<top>
// relative to the working directory.
// A packed top's output array: every scalar set to kOutputSentinel before the call, so that words the top
// must not write can be told from words it wrote.
constexpr double kOutputSentinel = -7.25;
template <class Word>
inline void fill_output_sentinel(Word* out, long depth) {
  for (long k = 0; k < depth; ++k)
    for (auto& v : out[k].v) v = static_cast<typename std::remove_reference<decltype(v)>::type>(kOutputSentinel);
}

// The checks of one output of a packed top: no nonzero padding lane in the words it wrote, no word written
// past them (words used .. depth - 1 still hold the sentinel).
template <class Word>
inline void check_output_words(Verdict& verdict, long padding, const Word* out, long used, long depth,
                               const char* what_written) {
  long touched = 0;
  for (long k = used; k < depth; ++k)
    for (const auto& v : out[k].v)
      if (!(v == static_cast<typename std::remove_const<typename std::remove_reference<decltype(v)>::type>::type>(
                     kOutputSentinel)))
        ++touched;
  verdict.check(padding == 0, (std::string("padding lanes of ") + what_written + " are zero").c_str(),
                std::to_string(padding) + " nonzero");
  verdict.check(touched == 0, (std::string("no write beyond ") + what_written).c_str(),
                std::to_string(touched) + " words written");
}

// The checks every packed top's testbench ends with: those of its (last) output, no heap allocation; the
// exit code.
template <class Word>
inline int finish_output_checks(Verdict& verdict, long padding, const Word* out, long used, long depth,
                                const char* what_written, const HeapCheck& heap) {
  check_output_words(verdict, padding, out, used, depth, what_written);
  check_no_heap(verdict, heap);
  return verdict.exit_code();
}

// The golden directory: argv[1] if given, else the build's (LMHLS_GOLDEN_DIR) or data/golden/<top>. A
// relative directory that holds no input.txt here is looked for from the working directory's ancestors:
// the scripts give it relative to their own folder (run_hls.tcl's csim_design -argv, hls_config.cfg's
// csim.argv), and the unified flow runs csim.exe a few folders below that (<work_dir>/hls/csim/build).
inline std::string golden_dir(int argc, char** argv, const char* top) {
  if (argc > 1) {
    const std::string given = argv[1];
    if (given.empty() || given[0] == '/') return given;
    std::string up;
    for (int level = 0; level <= 8; ++level, up += "../")
      if (std::ifstream(up + given + "/input.txt")) {
        if (level > 0) std::printf("golden data: %s%s (%s relative to an ancestor of the working directory)\n",
                                   up.c_str(), given.c_str(), given.c_str());
        return up + given;
      }
    return given;
  }
#ifdef LMHLS_GOLDEN_DIR
  (void)top;
  return LMHLS_GOLDEN_DIR;
#else
  return std::string("data/golden/") + top;
#endif
}

}  // namespace handoff
}  // namespace lmhls
