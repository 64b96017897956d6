// The evaluation and linearisation (Algorithm 1, lines 1-3: the cost, and each observation's error, analytic
// Jacobian blocks and robust weight) through a shipped top, in one pass: the host side of
// hls/tops/sba_jacobian_*.
//
// A top holds at most MaxCameras cameras and MaxObs observations per call; the cameras of a problem are
// cut into the camera runs of camera_runs.hpp (those of the camera-blocks, Y and e tops). Per call the host
// packs the cameras' observation counts and parameters, the measured image points of their observations
// (one contiguous range of the CCS order) and, for the call's points, their parameters and each
// observation's local point. The top returns the call's cost and writes each observation's Jacobian record
// (B, eps, A), the camera-blocks top's input (CameraBlocksDevice::run_records): the LM evaluates every
// candidate this way and keeps the records of an accepted one as its linearisation, so the host never forms
// A or B and no step takes a second pass. The records stay on the board (resident_buffer.hpp): only the
// call's cost comes back.
#pragma once

#include <vector>

#include "hls/common/robust_loss.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/jacobian_records.hpp"
#include "host/device/backend.hpp"
#include "host/device/camera_runs.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct JacobianTop {
  const char* name;
  bool single_precision;
  int max_cameras, max_obs, max_points;
  int term_ii;  // clocks per observation (the hardware model's choice, PartFit.TheShippedTopsAreThePairOfLeastRegret)
};

const std::vector<JacobianTop>& shipped_jacobian_tops();
// The shipped linearisation top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is listed.
const JacobianTop& jacobian_top_for(bool single_precision, Part part);

// The cost and the Jacobian records of a whole problem on a shipped top, call after call.
template <class T>
class JacobianDevice {
 public:
  // measured: 2 per observation in CCS order, kept for every run (the observations do not change);
  // placement: where the records are kept (design_memory.hpp decides).
  JacobianDevice(const DeviceOptions& options, const CameraRunLayout& layout, const T* measured,
                 Placement placement = Placement::kBoard);

  // At cameras (9 per camera) and points (3 per point), flat as the host's kernels hold them, under `loss` at
  // scale `loss_scale`: every observation's record into `records` (CameraBlocksWords<T>::kRecord words per
  // observation, CCS order) and the cost, 1/2 sum rho(|eps|^2), summed over the calls into `cost`. Returns
  // the cost's status as the template's evaluation does (kNonFinite, kCostOverflow or kOk); any other status
  // of a call fails naming it.
  sba::SbaStatus run(const T* cameras, const T* points, RobustLoss loss, T loss_scale,
                     ResidentArray<AxiWord512<T>>& records, sba::CostSum* cost);
  // Words of the records of the whole problem.
  std::size_t record_words() const { return record_words_; }
  // A buffer on the board for the records of the whole problem (one per linearisation point kept).
  ResidentArray<AxiWord512<T>> new_records() const {
    return ResidentArray<AxiWord512<T>>(options_, record_words_, HostCopy::kNone, placement_);
  }

  const JacobianTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one evaluation) moves each way.
  TransferBytes bytes_per_run() const { return bytes_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const { return buffer_bytes(measured_all_, counts_, obs_point_, cameras_, points_, measured_); }

 private:
  DeviceOptions options_;
  const JacobianTop& top_;
  std::vector<CameraRunCall> plan_;
  std::vector<sba::ObservedPoint<T>> measured_all_;  // every observation's, CCS order
  // Argument buffers at the plan's largest call, reused by every call; the records are written in place.
  std::vector<int> counts_, obs_point_;
  std::vector<AxiWord512<T>> cameras_, points_;
  std::vector<sba::ObservedPoint<T>> measured_;
  std::size_t record_words_ = 0;
  Placement placement_;
  TransferBytes bytes_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
