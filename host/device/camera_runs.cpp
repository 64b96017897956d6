#include "host/device/camera_runs.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/call_runs.hpp"
#include "host/device/run_top.hpp"

namespace lmhls::device {

std::vector<CameraRunCall> plan_camera_runs(const char* top, int max_cameras, int max_obs, int max_points,
                                            const CameraRunLayout& L) {
  const int obs_limit = std::min(max_obs, max_points);  // each observation names at most one new point
  std::vector<CameraRunCall> plan;
  std::vector<int> local;  // global point -> local id in the current call, -1 if none
  for (int first = 0; first < L.m;) {
    const int end = sba::call_run_end(first, L.m, L.cam_ptr.data(), max_cameras, obs_limit);
    const int o0 = L.cam_ptr[static_cast<std::size_t>(first)], o1 = L.cam_ptr[static_cast<std::size_t>(end)];
    if (o1 - o0 > obs_limit)
      fail_no_call_holds(top, "camera " + std::to_string(first) + " has " + std::to_string(o1 - o0) +
                                  " observations, more than " + std::to_string(obs_limit));
    CameraRunCall call;
    call.first_camera = first;
    call.first_obs = o0;
    for (int j = first; j < end; ++j)
      call.counts.push_back(L.cam_ptr[static_cast<std::size_t>(j) + 1] - L.cam_ptr[static_cast<std::size_t>(j)]);
    for (int o = o0; o < o1; ++o) {
      const int i = L.obs_point[static_cast<std::size_t>(o)];
      if (static_cast<std::size_t>(i) >= local.size()) local.resize(static_cast<std::size_t>(i) + 1, -1);
      if (local[static_cast<std::size_t>(i)] < 0) {
        local[static_cast<std::size_t>(i)] = static_cast<int>(call.points.size());
        call.points.push_back(i);
      }
      call.obs_local.push_back(local[static_cast<std::size_t>(i)]);
    }
    for (int i : call.points) local[static_cast<std::size_t>(i)] = -1;
    plan.push_back(std::move(call));
    first = end;
  }
  return plan;
}

}  // namespace lmhls::device
