// The back substitution (Algorithm 1, line 13) through a shipped top: the host side of
// hls/tops/sba_backsub_*.
//
// A top holds at most MaxPoints points and MaxTerms terms per call; the points of a problem are cut into
// runs of consecutive points by call_run_end (hls/sba/call_runs.hpp), the cut the cycle model
// prices too. Per call the host packs:
//   - each point's term count and its V*^-1 and eps_b words;
//   - the term records in the top's visiting order (pack_back_sub_terms), each naming a W block of the
//     call (the blocks its terms name, copied once in term order: every observation belongs to one point,
//     so the call's W blocks are its terms') and a camera;
//   - delta_a of every camera (the terms name global cameras; the problem must have at most MaxCameras).
// The plan depends on the visibility only, so it is made once per problem; each LM step then packs, calls
// and unpacks.
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/back_substitution.hpp"
#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct BackSubTop {
  const char* name;
  bool single_precision;
  int max_points, max_terms, max_obs, max_cameras;
};

const std::vector<BackSubTop>& shipped_back_sub_tops();
// The shipped back-substitution top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is
// listed.
const BackSubTop& back_sub_top_for(bool single_precision, Part part);

// The point side of the whole problem (host/ba/visibility.hpp's arrays).
struct BackSubLayout {
  int m, n;
  const std::vector<int>& point_ptr;   // n + 1
  const std::vector<int>& point_obs;   // per point, its observations (CCS indices)
  const std::vector<int>& obs_camera;  // per observation, its camera
};

// One call: points [first_point, first_point + counts.size()), its records with W blocks local to the call.
struct BackSubCallPlan {
  int first_point = 0;
  std::vector<int> counts;
  std::vector<sba::BackSubTerm> terms;  // w = local block, camera = global camera
  std::vector<int> w_obs;               // global observation of local W block b
};

// Cuts the points into calls of `top` (see above). Fails naming the point or the camera count that no call
// holds.
std::vector<BackSubCallPlan> plan_back_sub_calls(const BackSubTop& top, const BackSubLayout& layout);

// delta_b of a whole problem on a shipped top, call after call.
template <class T>
class BackSubDevice {
 public:
  BackSubDevice(const DeviceOptions& options, const BackSubLayout& layout);

  // delta_b (3 per point) from W (27 per observation), V*^-1 (9 per point), eps_b (3 per point) and
  // delta_a (9 per camera), flat as the host's kernels hold them.
  void run(const T* w, const T* vinv, const T* eps_b, const T* delta_a, T* delta_b);

  const BackSubTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one LM step) moves each way.
  TransferBytes bytes_per_run() const { return bytes_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const { return buffer_bytes(counts_, terms_, point_words_, w_, delta_a_, delta_b_); }

 private:
  DeviceOptions options_;
  const BackSubTop& top_;
  int m_;
  std::vector<BackSubCallPlan> plan_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<int> counts_;
  std::vector<sba::BackSubTerm> terms_;
  std::vector<AxiWord512<T>> point_words_, w_, delta_a_, delta_b_;
  TransferBytes bytes_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
