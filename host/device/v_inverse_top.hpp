// The point inverses V*^-1 (Algorithm 1, before line 9) through a shipped top: the host side of
// hls/tops/sba_vinv_*.
//
// A top holds at most MaxPoints points per call; the points of a problem are cut into runs of that many
// (the cut the cycle model prices, v_inverse_packed_cost). Per call the host packs V of the run's points
// (undamped: the top damps them, line 6 for the points) and unpacks V*^-1. A block that is not positive definite is not a device failure: the run reports it as
// the template does (run returns false), and the adjuster rejects the step.
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/v_inverse.hpp"
#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct VInverseTop {
  const char* name;
  bool single_precision;
  int max_points;
};

const std::vector<VInverseTop>& shipped_v_inverse_tops();
// The shipped inverse top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is listed.
const VInverseTop& v_inverse_top_for(bool single_precision, Part part);

// V*^-1 of a whole problem on a shipped top, call after call.
template <class T>
class VInverseDevice {
 public:
  VInverseDevice(const DeviceOptions& options, int points);

  // V*^-1 (9 per point) from V (9 per point, undamped: the top damps it by `damping`), flat as the host's
  // kernels hold them; false when a damped block is not positive definite (its inverse is then 0).
  bool run(const T* v, const sba::Damping<T>& damping, T* vinv);

  const VInverseTop& top() const { return top_; }
  int calls() const { return calls_; }
  // Bytes one run (every call of one LM step) moves each way.
  TransferBytes bytes_per_run() const { return bytes_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const { return buffer_bytes(in_, out_); }

 private:
  DeviceOptions options_;
  const VInverseTop& top_;
  int n_, calls_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<AxiWord512<T>> in_, out_;
  TransferBytes bytes_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
