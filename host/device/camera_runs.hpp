// The calls of the camera-side tops (Y blocks, hls/tops/sba_yblocks_*; right-hand side, sba_erhs_*): runs of
// consecutive cameras cut by call_run_end over cam_ptr (hls/sba/call_runs.hpp, the cut the cycle model
// prices), each with the points its observations see renumbered in first-use order, so that a call's
// point arrays hold only its own points. The plan depends on the visibility only, so it is made once per
// problem.
#pragma once

#include <vector>

namespace lmhls::device {

// The camera side of the whole problem (host/ba/visibility.hpp's arrays, CCS observation order).
struct CameraRunLayout {
  int m;
  const std::vector<int>& cam_ptr;    // m + 1
  const std::vector<int>& obs_point;  // per observation, its point
};

// One call: cameras [first_camera, first_camera + counts.size()), observations from first_obs on.
struct CameraRunCall {
  int first_camera = 0, first_obs = 0;
  std::vector<int> counts;     // observations per camera
  std::vector<int> obs_local;  // per observation of the call, its point in the call
  std::vector<int> points;     // global point of local point l
};

// Cuts the cameras into calls of at most max_cameras cameras and max_obs observations (a call's points are
// at most its observations, which max_points must hold too). Fails (ExitCode::kDeviceUnavailable) naming top
// and the camera that no call holds.
std::vector<CameraRunCall> plan_camera_runs(const char* top, int max_cameras, int max_obs, int max_points,
                                            const CameraRunLayout& layout);

}  // namespace lmhls::device
