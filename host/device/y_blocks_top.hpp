// The Y blocks (Algorithm 1, line 9) through a shipped top: the host side of hls/tops/sba_yblocks_*.
//
// A top holds at most MaxObs observations per call; the cameras of a problem are cut into the camera runs
// of camera_runs.hpp (the right-hand side's calls). Per call the host packs the call's W blocks (one
// contiguous range of the CCS order), the V*^-1 of the call's points and each observation's local point,
// and unpacks Y into the same range. Each LM step packs, calls and unpacks. In the adjuster W is where the
// camera-blocks top left it on the board (run_resident: the host sends only the indices and V*^-1), and Y
// stays there for the right-hand-side top while its copy comes back for the S-tile packing.
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/device/backend.hpp"
#include "host/device/camera_runs.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct YBlocksTop {
  const char* name;
  bool single_precision;
  int max_obs, max_points;
};

const std::vector<YBlocksTop>& shipped_y_blocks_tops();
// The shipped Y-block top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is listed.
const YBlocksTop& y_blocks_top_for(bool single_precision, Part part);

// Y of a whole problem on a shipped top, call after call.
template <class T>
class YBlocksDevice {
 public:
  // placement: where Y is kept, and where run_resident finds W (design_memory.hpp decides).
  YBlocksDevice(const DeviceOptions& options, const CameraRunLayout& layout, Placement placement = Placement::kBoard);

  // Y (27 per observation) from W (27 per observation) and V*^-1 (9 per point), flat as the host's kernels
  // hold them.
  void run(const T* w, const T* vinv, T* y);
  // The same with W read on the board (w_words: the camera-blocks top's, CameraBlocksDevice::w_words).
  void run_resident(const ResidentArray<AxiWord512<T>>& w_words, const T* vinv, T* y);
  // Y of every observation in the top's words, where the last run left it on the board (for ERhsDevice).
  const ResidentArray<AxiWord512<T>>& y_words() const { return y_words_; }

  const YBlocksTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one LM step) moves each way: run, and run_resident (no W sent).
  TransferBytes bytes_per_run() const { return bytes_; }
  TransferBytes bytes_per_run_resident() const { return bytes_resident_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths, and Y's host copy.
  std::size_t host_buffer_bytes() const {
    return buffer_bytes(obs_point_, w_, vinv_) + (y_words_.host() ? y_words_.bytes() : 0);
  }

 private:
  // Call `c` with W as argument w (packed on the host or on the board).
  void call_top(std::size_t c, const TopArg& w, const T* vinv, T* y);

  DeviceOptions options_;
  const YBlocksTop& top_;
  std::vector<CameraRunCall> plan_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<int> obs_point_;
  std::vector<AxiWord512<T>> w_, vinv_;
  ResidentArray<AxiWord512<T>> y_words_;  // Y of every observation, on the board and copied back
  TransferBytes bytes_, bytes_resident_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
