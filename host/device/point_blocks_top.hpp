// The point blocks (Algorithm 1, lines 4-5 by point: V_i, eps_b_i) through a shipped top: the host side of
// hls/tops/sba_ptblocks_*.
//
// A top holds at most MaxPoints points and MaxTerms terms per call; the points of a problem are cut into
// the point runs of point_runs.hpp (those of the back substitution, with this top's lanes). Per call the
// host packs each point's term count, the term records in the top's visiting order (term t names local
// point term t) and the point terms of the call's observations, copied from the camera blocks' output in
// that order, and unpacks V and eps_b. Each linearisation packs, calls and unpacks.
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/point_blocks.hpp"
#include "host/device/backend.hpp"
#include "host/device/point_runs.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct PointBlocksTop {
  const char* name;
  bool single_precision;
  int max_points, max_terms, max_obs;
};

const std::vector<PointBlocksTop>& shipped_point_blocks_tops();
// The shipped point-blocks top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is listed.
const PointBlocksTop& point_blocks_top_for(bool single_precision, Part part);

// V and eps_b of a whole problem on a shipped top, call after call.
template <class T>
class PointBlocksDevice {
 public:
  PointBlocksDevice(const DeviceOptions& options, const PointRunLayout& layout);

  // V (9 per point) and eps_b (3 per point) from the point terms of every observation, in the camera blocks'
  // words (CameraBlocksWords<T>::kPointTerm per observation, CCS order: CameraBlocksDevice::point_terms).
  void run(const AxiWord512<T>* point_terms, T* V, T* eps_b);

  const PointBlocksTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one linearisation) moves each way.
  TransferBytes bytes_per_run() const { return bytes_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const { return buffer_bytes(counts_, terms_, pt_, v_, eps_b_); }

 private:
  DeviceOptions options_;
  const PointBlocksTop& top_;
  std::vector<PointRunCall> plan_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<int> counts_, terms_;
  std::vector<AxiWord512<T>> pt_, v_, eps_b_;
  TransferBytes bytes_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
