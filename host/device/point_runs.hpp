// The calls of the point-side tops (point blocks, hls/tops/sba_ptblocks_*; back substitution, sba_backsub_*):
// runs of consecutive points cut by call_run_end over point_ptr (hls/sba/call_runs.hpp, the cut the cycle
// model prices), each with its terms in the visiting order of the top's point-group loop of `lanes` lanes
// (trip k L + l: point g + l's term k). The plan depends on the visibility only, so it is made once per
// problem.
#pragma once

#include <vector>

namespace lmhls::device {

// The point side of the whole problem (host/ba/visibility.hpp's arrays).
struct PointRunLayout {
  int n;
  const std::vector<int>& point_ptr;  // n + 1
  const std::vector<int>& point_obs;  // per point, its observations (CCS indices)
};

// One call: points [first_point, first_point + counts.size()), its terms' observations in visiting order
// (term t of the call names local block t: the host copies the blocks of obs[t] in that order).
struct PointRunCall {
  int first_point = 0;
  std::vector<int> counts;  // terms per point
  std::vector<int> obs;     // global observation of term t
};

// Cuts the points into calls of at most max_points points and max_terms terms. Fails
// (ExitCode::kDeviceUnavailable) naming top and the point that no call holds.
std::vector<PointRunCall> plan_point_runs(const char* top, int max_points, int max_terms, int lanes,
                                          const PointRunLayout& layout);

}  // namespace lmhls::device
