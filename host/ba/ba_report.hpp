// The JSON reports of a bundle adjustment, shared by `lmhls ba --json` (ba_command.cpp),
// `lmhls ba --colmap-model --json` (host/colmap/colmap_ba.cpp) and Python's lmhls.bundle_adjust, so every
// front end reports the same fields with the same names.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "host/ba/ba_settings.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/bundle_adjuster.hpp"

namespace lmhls {
namespace ba {

// The `hw_model` block: the modeled hardware cost of one iteration per step (compute, port and DRAM terms,
// hls/sba/sba_cycle_model.hpp), the S-tile engine and its variant fitting the part, the memory assumptions and
// the reduced-solve model.
nlohmann::json hw_model_json(const BaResult& r);

// Whether a modeled design fits the part (BaResult::part: DSP48 slices, BRAM18K, memory): the S-tile engine and
// linearisation variants that fit the DSP budget together beside the other shipped SBA tops (part_term_ii,
// part_jacobian_ii; design_dsp is theirs and the others' together, 0 when no pair fits) with the on-chip buffers of every step together
// (bram18k_design) within the BRAM; the steps whose own buffers exceed it; one line saying which engine
// fits and whether the whole design does.
int design_dsp(const BaResult& r);
bool model_fits_part(const BaResult& r);
std::vector<std::string> steps_over_bram(const BaResult& r);
std::string part_fit_line(const BaResult& r);

// The run priced on the shipped design of the part (the model reports the time to the solution, not only one
// iteration): the start (one evaluation and linearisation: the linearisation top's pass, the camera and point
// blocks), then per LM step the shipped design's iteration (part_total_cycles: the step's solve, the
// candidate's evaluation by the linearisation top and, for an accepted step, the camera and point blocks of
// the new point), less the camera and point blocks for a rejected step and less the evaluation too where the
// solve failed (no candidate). A time to the solution only when the run converged.
struct ModeledRun {
  int steps = 0, accepted = 0, rejected = 0, failed_solves = 0;
  long cycles = 0;
  double ms = 0;
  bool converged = false;
};
ModeledRun modeled_run(const BaResult& r);

// Which fields a summary has.
enum class SummaryFields {
  // `lmhls ba --json` and lmhls.bundle_adjust: cameras, points, observations, initial_cost, final_cost,
  // iterations, successful_iterations, failed_solves, status, time_s, setup_time_s, time_per_iteration_s, solver,
  // solver_reason, linear_iterations, peak_rss_mb, precision, jacobian, loss, loss_scale_px (with a robust
  // loss), hw_model, host_step_time_s.
  kFull,
  // `lmhls ba --colmap-model --json`: images (the cameras of the BAL problem), points, observations,
  // initial_cost, final_cost, iterations, status, solver, linear_iterations, precision, jacobian, loss,
  // loss_scale_px (with a robust loss), time_s.
  kColmap,
};

// What the iteration log prints after a rejected step: "(rejected)", or, when there was no step to judge,
// that the reduced system was not positive definite (float at small damping: docs/ba.md, Known limits).
std::string rejection_note(const IterationRecord& r);

// The summary of run `r` of `problem` with the options `settings` (as given, before to_options). Each front
// end adds its own input fields (problem, model, out, ...).
nlohmann::json summary_json(const BaResult& r, const BalProblem& problem, const BaSettings& settings,
                            SummaryFields fields);

}  // namespace ba
}  // namespace lmhls
