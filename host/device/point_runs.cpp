#include "host/device/point_runs.hpp"

#include <string>

#include "hls/sba/call_runs.hpp"
#include "hls/sba/point_blocks.hpp"
#include "host/device/run_top.hpp"

namespace lmhls::device {

std::vector<PointRunCall> plan_point_runs(const char* top, int max_points, int max_terms, int lanes,
                                          const PointRunLayout& L) {
  std::vector<PointRunCall> plan;
  for (int first = 0; first < L.n;) {
    const int end = sba::call_run_end(first, L.n, L.point_ptr.data(), max_points, max_terms);
    const int terms = L.point_ptr[static_cast<std::size_t>(end)] - L.point_ptr[static_cast<std::size_t>(first)];
    if (terms > max_terms)
      fail_no_call_holds(top, "point " + std::to_string(first) + " has " + std::to_string(terms) +
                                  " observations, more than " + std::to_string(max_terms));
    PointRunCall call;
    call.first_point = first;
    call.counts.resize(static_cast<std::size_t>(end - first));
    call.obs.resize(static_cast<std::size_t>(terms));
    sba::pack_point_block_terms(first, end - first, lanes, L.point_ptr.data(), L.point_obs.data(), call.counts.data(),
                                call.obs.data());
    plan.push_back(std::move(call));
    first = end;
  }
  return plan;
}

}  // namespace lmhls::device
