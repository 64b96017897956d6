// Host-side wrapper of the RFM LM kernel: normalises the matches (Hartley), runs the kernel in
// C-simulation in the chosen precision and architecture, denormalises F and reports residuals in pixels of
// the original images.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "hls/rfm/rfm_types.hpp"
#include "host/device/backend.hpp"

namespace lmhls {

struct Match {
  double x1, y1, x2, y2;  // pixels: point in image 1, its partner in image 2
};

enum class Precision { kDouble, kFloat };

// The architecture, residual, loss and solver are the kernel's own enums (hls/rfm/rfm_types.hpp,
// hls/lm/lm_types.hpp, hls/common/robust_loss.hpp); the precision picks the kernel's scalar type.
struct RefineOptions {
  RfmArch arch = RfmArch::kStream;
  Precision precision = Precision::kDouble;
  RfmResidual residual = RfmResidual::kSymmetric;
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 1.0;  // robust-loss scale, pixels of the original images
  LmSolver solver = LmSolver::kLdlt;
  int max_iterations = 200;
  device::DeviceOptions device;  // where the kernel runs: the template (default), a shipped top in C-sim or XRT
};

// Modeled hardware cost of one refinement: filled from the kernel's cycle model.
struct HwModel {
  std::string arch, precision;
  double clock_mhz = 0;
  long cycles = 0;
  double latency_ms = 0;
  int dsp_estimate = 0;
  std::vector<std::pair<std::string, long>> per_stage;  // stage name -> cycles summed over the run
  // The call on a board: the backend that ran, the shipped top the figures are for ("" when no shipped top
  // holds the matches: the figures above are then of the kernel template, not of shipped hardware), the
  // bytes its buffers move each way, their time over the part's host link, the per-call overhead, and
  // kernel + transfers + overhead.
  std::string backend, top;
  std::string part;       // the FPGA part priced (RefineOptions::device.part; --part)
  int part_dsp = 0;        // its DSP slices
  bool fits_part = true;  // dsp_estimate within them
  long to_device_bytes = 0, from_device_bytes = 0;
  double transfer_ms = 0, call_overhead_ms = 0, end_to_end_ms = 0;
};

struct RefineResult {
  Eigen::Matrix3d F;  // x2^T F x1 = 0; unit Frobenius norm, largest-magnitude entry positive, rank 2
  std::string status;  // converged | max_iterations | singular | non_finite_input
  int iterations = 0, case1 = 0, case2 = 0;
  int matches = 0;
  double rms_initial_px = 0, rms_final_px = 0;  // RMS of the per-match residual f_i, original pixels
  // What the LM minimised, sum_i rho(f_i^2) in px^2 over these matches (rho: the loss at its scale; the
  // plain sum of squares without one), at F_init and at F, evaluated on the host in double. It falls or
  // stays while the RMS above, an unweighted figure, may rise: a robust loss trades residuals.
  double objective_initial = 0, objective_final = 0;
  RfmResidual residual = RfmResidual::kSampson;
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 0;
  std::vector<double> residuals_px;              // f_i at the refined F, original pixels
  std::string precision, arch;
  HwModel hw_model;
};

// The objective refine_fundamental minimises (RefineResult::objective_*) at an arbitrary F.
double refine_objective(const Eigen::Matrix3d& F, const std::vector<Match>& matches, const RefineOptions& options);

// The kernel's maximum number of matches (runtime n must not exceed it).
int refine_max_matches();

// Refines F_init on `matches`. Throws UserError on too few matches, non-finite input or degenerate
// point sets (collinear or coincident in either image).
RefineResult refine_fundamental(const std::vector<Match>& matches, const Eigen::Matrix3d& F_init,
                                const RefineOptions& options);

// Normalised 8-point estimate (Hartley), rank 2 enforced. Throws UserError as above.
Eigen::Matrix3d eight_point_fundamental(const std::vector<Match>& matches);

// Per-match residual in pixels of the chosen kind (symmetric epipolar distance of the seed, eq. 11, or
// Sampson distance) for an arbitrary F, computed in double on the host.
std::vector<double> fundamental_residuals_px(const Eigen::Matrix3d& F, const std::vector<Match>& matches,
                                             RfmResidual kind = RfmResidual::kSymmetric);
double rms(const std::vector<double>& values);

// F normalised as reported: unit Frobenius norm, largest-magnitude entry positive.
Eigen::Matrix3d canonical_fundamental(const Eigen::Matrix3d& F);

// The device part of hw_model in one line: "backend csim, top rfm_lm_stream_double_m1024: 9672 B to the
// board, 108 B back, 0.003 ms over the link + 0.025 ms per call = 1.234 ms end to end", or that no shipped
// top holds `matches` matches.
std::string device_summary(const HwModel& hw, int matches);
// The objective in words: "sum cauchy rho(f^2) at 0.5 px of the sampson distance f".
std::string objective_description(const RefineResult& result);

// JSON fields of the core: F, status, matches, rms_initial_px, rms_final_px, iterations, precision,
// arch, hw_model.
nlohmann::json to_json(const RefineResult& result);

// Parsing of the text formats (throw UserError naming the file and line).
std::vector<Match> read_matches_file(const std::string& path);
Eigen::Matrix3d read_matrix_file(const std::string& path);  // 9 finite numbers, row-major

}  // namespace lmhls
