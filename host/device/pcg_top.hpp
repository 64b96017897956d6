// The reduced solve (Algorithm 1, line 12: S delta_a = e by PCG) through a shipped top: the host side of
// hls/tops/sba_pcg_*.
//
// One call solves the whole reduced system, every CG iteration on the device: the top keeps the CG vectors
// on chip (9 words per camera), so it holds at most MaxCameras cameras, and it streams the tiles (at most
// MaxPairs) once per product. CG cannot be cut into calls by cameras, as the other steps are (each product
// needs every tile); a problem over the top's maxima fails at construction, naming them. Per call the host
// sends the pair list and the diagonal indices (fixed per problem), the tiles and e; it receives delta_a
// and the three report words. The Schur-Jacobi blocks the top forms are a buffer of the board (a device
// scratch: nothing crosses the link).
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "host/device/backend.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct PcgTop {
  const char* name;
  bool single_precision;
  int max_cameras, max_pairs, max_iterations;
};

const std::vector<PcgTop>& shipped_pcg_tops();
// The shipped PCG top of this precision in the design of `part`, or null when the part's design has none
// (the KC705's: hls/tops/shipped_tops.txt says why).
const PcgTop* pcg_top_or_null(bool single_precision, Part part);

// The reduced solve of one problem's pair list on a shipped top.
template <class T>
class PcgDevice {
 public:
  // pair_cam: 2 per tile, the S-tile engine's order; diag_pair: each camera's diagonal tile. Fails
  // (ExitCode::kDeviceUnavailable) when the part has no PCG top or the problem exceeds its maxima.
  PcgDevice(const DeviceOptions& options, int m, const std::vector<int>& pair_cam, const std::vector<int>& diag_pair);

  // delta_a (9 per camera) from S (81 per tile, pair order) and e (9 per camera), by pcg_solve's rules.
  // Returns the kernel's status (kOk, kSingular, kNonFinite) with its report; a refused call fails.
  sba::SbaStatus run(const T* S, const T* e, T tolerance, int max_iterations, T model_tolerance, T* delta_a,
                     sba::PcgReport<T>* report);

  const PcgTop& top() const { return top_; }
  int calls() const { return 1; }
  // Bytes one run moves each way.
  TransferBytes bytes_per_run() const { return bytes_; }
  // Bytes the last run's call moved each way (transfer_bytes of the call made).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers.
  std::size_t host_buffer_bytes() const { return buffer_bytes(s_, e_, x_) + sizeof(int) * (pair_cam_.size() + diag_pair_.size()); }

 private:
  DeviceOptions options_;
  const PcgTop& top_;
  int m_;
  std::vector<int> pair_cam_, diag_pair_;
  std::vector<AxiWord512<T>> s_, e_, x_;
  ResidentArray<AxiWord512<T>> minv_;  // the Schur-Jacobi blocks, on the board only
  TransferBytes bytes_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
