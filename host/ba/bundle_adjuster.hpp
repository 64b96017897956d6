// The LM bundle adjuster: Algorithm 1 of the seed inside a trust-region Levenberg-Marquardt loop with the
// step control Ceres uses (so results and iteration counts compare one to one with Ceres's solver).
//
// Per iteration (kernels of hls/sba/ in C-simulation, precision T):
//   augment U, V with mu = 1/radius -> V*^-1 -> Y -> S tiles (S-tile engine) -> e -> solve S delta_a = e
//   (host: dense Cholesky, CHOLMOD or PCG; matrix-free PCG skips the S tiles) -> back-substitution delta_b
//   -> candidate cost.
// Step control: rho = actual / model reduction, model reduction = delta.g - |J delta|^2 / 2 with
// g = J^T eps. rho > 1e-3 accepts the step and widens the radius by 1 / max(1/3, 1 - (2 rho - 1)^3);
// otherwise the radius shrinks by a factor that doubles on consecutive failures. Projections, the
// Jacobian and U, V, W, eps_a, eps_b are recomputed only after an accepted step.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "hls/sba/pcg_cycle_model.hpp"
#include "hls/sba/robust_loss.hpp"
#include "hls/sba/sba_layout.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/free_parameters.hpp"
#include "host/ba/reduced_solver.hpp"
#include "host/ba/visibility.hpp"
#include "host/device/backend.hpp"

namespace lmhls::ba {

struct BaOptions {
  int max_iterations = 50;
  SolverKind solver = SolverKind::kAuto;
  PcgSettings pcg;  // forcing tolerance and CG iteration limit of --solver pcg
  // Called once after set-up with the solver in use and why it was chosen (for the log).
  std::function<void(const std::string& solver, const std::string& reason)> on_solver;
  bool use_float = false;
  sba::JacobianMode jacobian = sba::JacobianMode::kAnalytic;
  sba::DampingMode damping = sba::DampingMode::kDiagonal;
  // Robust loss (hls/common/robust_loss.hpp, hls/sba/robust_loss.hpp): the cost is 1/2 sum rho(|eps|^2)
  // with scale loss_scale (px); kNone is plain least squares. Costs reported (initial, final, per
  // iteration) are the robust ones.
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1.0;
  double initial_radius = 1e4;          // Ceres default initial_trust_region_radius
  double max_radius = 1e16;             // Ceres max_trust_region_radius
  double min_radius = 1e-32;            // Ceres min_trust_region_radius
  double function_tolerance = 1e-6;     // |cost change| / cost
  double gradient_tolerance = 1e-10;    // max |g|
  double parameter_tolerance = 1e-8;    // |delta| <= tol * (|x| + tol)
  double min_relative_decrease = 1e-3;  // rho threshold
  double min_diagonal = 1e-6, max_diagonal = 1e32;  // clamp of diag(J^T J) in the damping
  // Where the camera and point blocks (U, W, eps_a; V, eps_b: Algorithm 1, lines 4-5), V*^-1, the Y blocks
  // (line 9), the S tiles (line 10), the right-hand side (line 11) and the back substitution (line 13) are
  // computed: the kernel templates (default) or the shipped tops of this precision, in C-simulation or
  // through XRT, as many calls as the problem needs (host/device/camera_blocks_top.hpp,
  // point_blocks_top.hpp, v_inverse_top.hpp, y_blocks_top.hpp, s_tile_top.hpp, e_rhs_top.hpp,
  // back_sub_top.hpp). The other steps run as templates on every backend.
  device::DeviceOptions device;
  // The camera parameters optimised (free_parameters.hpp): empty = all 9 of every camera, each its own (BAL).
  // Otherwise shared (a COLMAP camera's intrinsics, one for all its images) or held; the reduced solve is
  // then over the free parameters (reduced_solver.hpp, CHOLMOD, whatever `solver` says).
  FreeParameters free;
  // Threads for the steps that split (Jacobian, U/V/W, gradients, Y, e, back substitution, the S tiles, the
  // PCG products; parallel_steps.hpp, parallel_schur.hpp): 0 = every hardware thread. Results
  // are the same bits for every count (host/ba/parallel_schur.hpp).
  int threads = 0;
};

struct IterationRecord {
  int iteration = 0;
  double cost = 0, cost_change = 0, gradient_max = 0, step_norm = 0, radius = 0, rho = 0;
  bool accepted = false;
  bool solve_failed = false;  // no step: V* or S not positive definite as this precision formed it (rejected)
  int linear_iterations = 0;  // CG iterations of this step's reduced solve (0 for direct solvers)
  double iteration_time_s = 0, total_time_s = 0;
};

// Modeled hardware time of one iteration, per step of Algorithm 1 (sba_cycle_model.hpp).
struct StepModel {
  std::string step;
  long cycles = 0;
  double ms = 0;
  // Roofline terms of the step (hls/fpu/memory_model.hpp): compute schedule, busiest m_axi bundle and
  // DRAM, in clocks; on-chip buffers in BRAM18K; bandwidth_bound = cycles exceed the compute schedule.
  long compute_cycles = 0, port_cycles = 0, dram_cycles = 0, bram18k = 0;
  bool bandwidth_bound = false;
};

// How a run ended. After each step the adjuster tests, in Ceres's order, the step against
// parameter_tolerance (kConvergedParameter), the cost change against function_tolerance
// (kConvergedFunction), the gradient against gradient_tolerance (kConvergedGradient, also tested before the
// first step) and the trust-region radius against min_radius (kFailed); else it stops at the iteration
// limit (kMaxIterations). kNonFinite: nothing was adjusted (BaResult::non_finite_reason says why).
enum class BaStatus {
  kConvergedFunction,
  kConvergedGradient,
  kConvergedParameter,
  kMaxIterations,
  kFailed,
  kNonFinite,
};

// The status as the reports name it: converged_function, converged_gradient, converged_parameter,
// max_iterations, failed, non_finite.
const char* status_name(BaStatus s);

// Why the options cannot run, in words for a usage error line, or empty: central differences on a device
// backend (the linearisation tops compute the analytic Jacobian). Front ends refuse it before any output
// (to_options); the adjuster refuses it too.
std::string jacobian_backend_conflict(const BaOptions& o);

// A step run on a shipped top (BaOptions::device): which top, how many calls one LM step takes and the
// bytes they move each way over the host link (with their modeled time, KC705 PCIe).
struct TopUse {
  std::string top;  // empty: the step ran as the kernel template
  int calls = 0;
  long to_device_bytes = 0, from_device_bytes = 0;
  double transfer_ms = 0, call_overhead_ms = 0;
};

struct BaResult {
  BaStatus status = BaStatus::kNonFinite;
  // With status non_finite, why, in words that follow the problem's name in an error line: a value of
  // the problem that is not finite in the working precision (a finite 1e159 is inf in float), or a cost at
  // the initial parameters that is not finite. Nothing is adjusted then; `refined` is the input rounded to
  // the working precision.
  std::string non_finite_reason;
  int iterations = 0, successful = 0;
  // Both in double, of the start and of `refined` (in float, the start rounded to float), so they compare.
  double initial_cost = 0, final_cost = 0;
  // In float, non-empty when the steps float accepted raised the double cost: `refined` is then the start
  // and this says so in words that follow the problem's name in a warning line.
  std::string precision_warning;
  double time_s = 0, setup_time_s = 0;
  std::vector<IterationRecord> log;
  // Host time per step summed over the run, seconds.
  std::vector<std::pair<std::string, double>> host_step_time_s;
  std::vector<StepModel> hw_model;  // per iteration at the FPU clock
  double clock_mhz = 0, mac_utilisation = 0;
  long s_engine_cycles = 0, s_useful_macs = 0;
  // External-memory bytes of the S-tile step: the shipped engine's, and the fewest any design can move
  // (sba::s_tile_dram_lower_bound).
  long s_engine_dram_bytes = 0, s_tile_dram_lower_bound = 0;
  int s_engine_dsp = 0;  // DSP48 estimate of the engine's MAC array at the modeled precision
  int back_sub_dsp = 0;  // DSP48 estimate of the back-substitution top (sba_cycle_model.hpp, back_sub_dsp)
  int e_rhs_dsp = 0;     // of the right-hand-side top (e_rhs_dsp)
  int y_blocks_dsp = 0;  // of the Y-block top (y_blocks_dsp)
  int v_inverse_dsp = 0; // of the inverse top (v_inverse_dsp)
  int jacobian_dsp = 0;       // of the linearisation top at its fastest II (jacobian_dsp)
  int camera_blocks_dsp = 0;  // of the camera-blocks top (camera_blocks_dsp)
  int point_blocks_dsp = 0;   // and of the point-blocks top (point_blocks_dsp)
  int tops_beside_engine_dsp = 0;  // the six from back_sub_dsp on: they share the part with the engine
  // The reduced solve's shipped top in the part's design (hls/tops/sba_pcg_*; empty where the part has none,
  // the KC705), its DSP48 (pcg_top_dsp, in design_dsp) and the URAM of its on-chip vectors (uram_design).
  std::string pcg_top;
  int pcg_top_dsp = 0;
  long uram_design = 0;
  // The part the model prices (BaOptions::device.part; --part): its DSP48, BRAM18K, URAM and memory are the
  // budgets below, its memory channels and host link the steps' and transfers' rates.
  device::PartSpec part = device::part_spec(device::Part::kKc705);
  // The design on the part: the shipped S-tile engine (its TermII) and linearisation (its II)
  // tops, which share the DSP left beside the others (tops_beside_engine_dsp): the engine's clocks per term,
  // DSP, cycles and utilisation, the linearisation's II, DSP and cycles, and the iteration total with both.
  // 0 when the model has no variant of the shipped engine. Whether the design fits: design_dsp (ba_report).
  int part_term_ii = 0, part_dsp = 0;
  int part_jacobian_ii = 0, part_jacobian_dsp = 0;
  long part_jacobian_cycles = 0;
  // The pairs the search weighed: per linearisation variant (its memory's pace and 2, 4, 8 times it) the
  // fastest engine beside it that fits; part_best_pair indexes the fastest pair for this problem (-1: none
  // fits), what a design for this problem alone would take (the shipped pair is chosen over several).
  struct DesignPair {
    int jacobian_ii = 0, term_ii = 0, dsp = 0;  // dsp: the two together
    long cycles = 0;                            // the linearisation's and the engine's together
  };
  std::vector<DesignPair> part_pairs;
  int part_best_pair = -1;
  long part_engine_cycles = 0, part_total_cycles = 0;
  double part_mac_utilisation = 0;
  // The largest TermII that fits and reaches the same modeled engine cycles (within 1%) as part_term_ii:
  // when the engine is bandwidth-bound, sharing the multipliers further costs no time and saves DSP.
  int part_balanced_term_ii = 0, part_balanced_dsp = 0;
  long s_engine_compute_cycles = 0;  // the engine's compute schedule alone (s_engine_cycles is modeled)
  long bram18k_design = 0;  // on-chip buffers of every step summed, the design's (part.bram18k the budget)
  // External memory the shipped SBA tops of the precision address at once (device::sba_design_memory;
  // part.external_bytes the budget): their m_axi arrays at their depths (a fixed size, since a problem of any size is
  // cut into their calls), and when they fit beside them the problem-sized buffers that stay on the board
  // between tops (device_resident; device_resident_bytes of the total).
  long device_bytes = 0;
  bool device_resident = false;
  long device_resident_bytes = 0;
  // On a device backend: whether the run kept the records, W and Y on the board (the same decision against
  // DeviceOptions::board_memory_bytes, the part's).
  bool kept_on_board = false;
  // The calls of the shipped S-tile top the model prices the S tiles in (plan_s_tile_calls); 0, with
  // s_tile_calls_problem saying why, when the run's layout gives no plan (then no design fits).
  int s_tile_calls = 0;
  std::string s_tile_calls_problem;
  int pairs = 0, terms = 0;
  // The modeled reduced solve (hw_model's s_solve): "pcg" when the run used pcg (PCG datapath of
  // pcg_cycle_model.hpp at the run's mean CG iterations per step), else "dense_cholesky" (s_solve.hpp; the
  // host's CHOLMOD / Eigen factorisations have no hardware model). pcg_model is filled either way.
  std::string s_solve_model;
  double cg_iterations_per_step = 0;
  sba::PcgCycleReport pcg_model{};
  std::string solver;  // the solver used (kAuto resolved)
  std::string solver_reason;  // why (for kAuto), else "requested"
  int threads = 1;  // threads the run used
  // Where the device steps ran (BaOptions::device): the camera and point blocks, V*^-1, the Y blocks, the S
  // tiles, the right-hand side and the back substitution.
  std::string backend = "template";
  TopUse jacobian_use, camera_blocks_use, point_blocks_use, v_inverse_use, y_use, s_tile_use, e_rhs_use, back_sub_use;
  TopUse pcg_use;  // the reduced solve, when it ran on the part's PCG top (--solver pcg); else no top
  long linear_iterations = 0;  // CG iterations summed over the run (pcg)
  // Peak resident set of the process so far (getrusage ru_maxrss), measured when the run ends.
  double peak_rss_mb = 0;
  BalProblem refined;  // the problem at the final parameters
};

using IterationCallback = std::function<void(const IterationRecord&)>;

// Runs the adjuster on `problem`. The returned `refined` has the same observations and the final
// parameters. Throws UserError(kInputMalformed) if the problem is larger than the kernels' maxima.
BaResult bundle_adjust(const BalProblem& problem, const BaOptions& options, const IterationCallback& on_iteration = {});

}  // namespace lmhls::ba
