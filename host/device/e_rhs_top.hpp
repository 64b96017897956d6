// The right-hand side of the reduced camera system (Algorithm 1, line 11) through a shipped top: the host
// side of hls/tops/sba_erhs_*.
//
// A top holds at most MaxCameras cameras and MaxObs observations per call; the cameras of a problem are
// cut into the camera runs of camera_runs.hpp. Per call the host packs the cameras' observation counts
// and eps_a, their Y blocks (one contiguous range of the CCS order) and, for the call's points, their eps_b
// and each observation's local point. Each LM step packs, calls and unpacks. In the adjuster Y is where the
// Y-block top left it on the board (run_resident).
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "host/device/backend.hpp"
#include "host/device/camera_runs.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct ERhsTop {
  const char* name;
  bool single_precision;
  int max_cameras, max_obs, max_points;
};

const std::vector<ERhsTop>& shipped_e_rhs_tops();
// The shipped right-hand-side top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is
// listed.
const ERhsTop& e_rhs_top_for(bool single_precision, Part part);

// e of a whole problem on a shipped top, call after call.
template <class T>
class ERhsDevice {
 public:
  ERhsDevice(const DeviceOptions& options, const CameraRunLayout& layout);

  // e (9 per camera) from eps_a (9 per camera), Y (27 per observation) and eps_b (3 per point), flat as
  // the host's kernels hold them.
  void run(const T* eps_a, const T* y, const T* eps_b, T* e);
  // The same with Y read on the board (y_words: the Y-block top's, YBlocksDevice::y_words).
  void run_resident(const T* eps_a, const ResidentArray<AxiWord512<T>>& y_words, const T* eps_b, T* e);

  const ERhsTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one LM step) moves each way: run, and run_resident on y_words (no Y sent
  // when the Y-block top left it on the board: the buffer itself says where it is).
  TransferBytes bytes_per_run() const { return bytes_; }
  TransferBytes bytes_per_run_resident(const ResidentArray<AxiWord512<T>>& y_words) const {
    return y_words.on_board() ? TransferBytes{bytes_.to_device - y_bytes_, bytes_.from_device} : bytes_;
  }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const { return buffer_bytes(counts_, obs_point_, y_, eps_b_, eps_a_, e_); }

 private:
  DeviceOptions options_;
  const ERhsTop& top_;
  std::vector<CameraRunCall> plan_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<int> counts_, obs_point_;
  std::vector<AxiWord512<T>> y_, eps_b_, eps_a_, e_;
  TransferBytes bytes_;
  long y_bytes_ = 0;  // of bytes_.to_device: the Y blocks
  TransferBytes moved_;

  // Call `c` with Y as argument y (packed on the host or on the board).
  void call_top(std::size_t c, const TopArg& y, const T* eps_a, const T* eps_b, T* e);
};

}  // namespace lmhls::device
