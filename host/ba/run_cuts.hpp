// How the host's parallel steps cut their work (parallel_schur.hpp, parallel_steps.hpp): into consecutive
// ranges of about equal weight, decided by the data only, never by the thread count, so that every thread
// count runs the same ranges and gives the same bits.
#pragma once

#include <algorithm>
#include <vector>

#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {

// Cuts 0 .. count - 1 into consecutive ranges of about `per` weight each (weight(i) of item i): range r is
// begin[r] .. begin[r + 1] - 1.
template <class Weight>
std::vector<int> cut(int count, long per, Weight weight) {
  std::vector<int> begin = {0};
  long acc = 0;
  for (int i = 0; i < count; ++i) {
    acc += weight(i);
    if (acc >= per && i + 1 < count) {
      begin.push_back(i + 1);
      acc = 0;
    }
  }
  begin.push_back(count);
  return begin;
}

// Work per range of the per-observation, per-camera and per-point steps: 2^14 observations, tens of
// microseconds of work or more against a hand-off of about a microsecond, and enough ranges that a few
// dozen threads share them evenly.
constexpr long kObsPerRun = 1 << 14;

inline std::vector<int> observation_runs(const Visibility& v) {
  return cut(v.nnz, kObsPerRun, [](int) { return 1L; });
}

// Cameras weighed by their observations.
inline std::vector<int> camera_runs(const Visibility& v) {
  return cut(v.m, kObsPerRun, [&](int j) { return 1L + v.cam_ptr[j + 1] - v.cam_ptr[j]; });
}

// Points in groups of `lanes` (a kernel's point groups, cut only between them), weighed by observations.
inline std::vector<int> point_runs(const Visibility& v, int lanes) {
  const int groups = (v.n + lanes - 1) / lanes;
  std::vector<int> begin = cut(groups, kObsPerRun, [&](int g) {
    const int lo = lanes * g, hi = std::min(v.n, lo + lanes);
    return 1L + v.point_ptr[hi] - v.point_ptr[lo];
  });
  for (int& g : begin) g = std::min(v.n, lanes * g);
  return begin;
}

// f(first, count) for every range of a cut (`begin` as cut() returns it), spread over `pool`.
template <class F>
void for_each_run(WorkerPool& pool, const std::vector<int>& begin, F f) {
  pool.run(static_cast<int>(begin.size()) - 1, [&](int r) { f(begin[r], begin[r + 1] - begin[r]); });
}

// for_each_run with an f that says whether its range succeeded: true when every range did.
template <class F>
bool all_runs(WorkerPool& pool, const std::vector<int>& begin, F f) {
  std::vector<char> ok(begin.size() - 1, 1);
  pool.run(static_cast<int>(ok.size()), [&](int r) { ok[r] = f(begin[r], begin[r + 1] - begin[r]) ? 1 : 0; });
  return std::all_of(ok.begin(), ok.end(), [](char x) { return x != 0; });
}

}  // namespace lmhls::ba
