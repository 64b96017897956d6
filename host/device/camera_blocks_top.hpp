// The camera blocks (Algorithm 1, lines 4-5 by camera: U_j, eps_a_j, W_ij) through a shipped top: the host
// side of hls/tops/sba_camblocks_*.
//
// A top holds at most MaxCameras cameras and MaxObs observations per call; the cameras of a problem are
// cut into the camera runs of camera_runs.hpp (those of the Y and e tops). Per call the host packs the
// cameras' observation counts and their observations' Jacobian records (B, eps, A: one contiguous range of
// the CCS order, pack_jacobian_records) and unpacks W, U and eps_a; the point terms stay in the top's words,
// the point blocks' input (point_blocks_top.hpp). Each linearisation packs, calls and unpacks; with the
// linearisation top (jacobian_top.hpp) the records are the ones that top wrote, read where it left them
// on the board (run_records: the host packs only the counts).
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/camera_blocks.hpp"
#include "host/device/backend.hpp"
#include "host/device/camera_runs.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct CameraBlocksTop {
  const char* name;
  bool single_precision;
  int max_cameras, max_obs;
};

const std::vector<CameraBlocksTop>& shipped_camera_blocks_tops();
// The shipped camera-blocks top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is listed.
const CameraBlocksTop& camera_blocks_top_for(bool single_precision, Part part);

// U, W and eps_a of a whole problem on a shipped top, call after call.
template <class T>
class CameraBlocksDevice {
 public:
  // placement: where W is kept, and where run_records finds the records (design_memory.hpp decides).
  CameraBlocksDevice(const DeviceOptions& options, const CameraRunLayout& layout,
                     Placement placement = Placement::kBoard);

  // U (81 per camera), W (27 per observation) and eps_a (9 per camera) from A (18 per observation), B (6)
  // and the errors (2), flat as the host's kernels hold them; and each observation's point terms, in the
  // top's words (CameraBlocksWords<T>::kPointTerm per observation, CCS order), for the point blocks.
  void run(const T* A, const T* B, const T* error, T* U, T* W, T* eps_a);
  // The same from the Jacobian records of every observation (CCS order, CameraBlocksWords<T>::kRecord
  // words each) as the linearisation top writes them (jacobian_top.hpp), where it left them on the board.
  void run_records(const ResidentArray<AxiWord512<T>>& records, T* U, T* W, T* eps_a);
  const AxiWord512<T>* point_terms() const { return pt_all_.data(); }
  // W of every observation in the top's words (CameraBlocksWords<T>::kBlock each, CCS order), where the last
  // run left it on the board, for the Y-block top (y_blocks_top.hpp).
  const ResidentArray<AxiWord512<T>>& w_words() const { return w_words_; }

  const CameraBlocksTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one linearisation) moves each way: run, which sends the records it packs,
  // and run_records, which finds them on the board.
  TransferBytes bytes_per_run() const { return bytes_; }
  TransferBytes bytes_per_run_from_records() const { return bytes_from_records_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const {
    return buffer_bytes(counts_, jac_, pt_, u_, eps_a_, pt_all_) + (w_words_.host() ? w_words_.bytes() : 0);
  }

 private:
  // Calls call `call` on its records (argument jac: its observations' kRecord words each, on the host or
  // on the board), then unpacks.
  void call_top(std::size_t call, const TopArg& jac, T* U, T* W, T* eps_a);

  DeviceOptions options_;
  const CameraBlocksTop& top_;
  std::vector<CameraRunCall> plan_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<int> counts_;
  std::vector<AxiWord512<T>> jac_, pt_, u_, eps_a_;
  std::vector<AxiWord512<T>> pt_all_;  // the point terms of every observation, call after call
  ResidentArray<AxiWord512<T>> w_words_;  // W of every observation, on the board and copied back
  TransferBytes bytes_, bytes_from_records_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
