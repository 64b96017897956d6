#include "host/ba/ba_report.hpp"

#include <cstdio>
#include <string>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/sba_cycle_model.hpp"

namespace lmhls {
namespace ba {
namespace {

nlohmann::json roofline_json(const StepRoofline& r) {
  return {{"cycles", r.cycles()},
          {"compute_cycles", r.compute_cycles},
          {"port_cycles", r.port_cycles},
          {"dram_cycles", r.dram_cycles},
          {"bandwidth_bound", r.bandwidth_bound()}};
}

nlohmann::json device_json(const std::string& backend, const TopUse& u);

nlohmann::json s_solve_json(const BaResult& r) {
  const sba::PcgCycleReport& p = r.pcg_model;
  nlohmann::json pcg = {{"per_cg_iteration",
                         {{"cycles", p.iteration_cycles},
                          {"ms", p.iteration_cycles / (r.clock_mhz * 1e3)},
                          {"product", roofline_json(p.product)},
                          {"precondition", roofline_json(p.precondition)},
                          {"vectors", roofline_json(p.vectors)}}},
                        {"setup_per_solve", roofline_json(p.setup)},
                        {"residual_reset", roofline_json(p.reset)},
                        {"residual_reset_period", sba::kPcgResidualResetPeriod},
                        {"s_on_chip", p.s_on_chip},
                        {"blocks_on_chip", p.blocks_on_chip},
                        {"vectors_on_chip", p.vectors_on_chip},
                        {"bram18k", p.bram18k},
                        {"dsp_dedicated", p.dsp_dedicated},
                        {"dsp_shared_with_engine", p.dsp_shared_extra},
                        // A shipped top is in design_dsp already; the shared datapath would add its row unit
                        // (dedicated) or nothing (shared).
                        {"part_fit_dedicated", r.part_term_ii > 0 && design_dsp(r) + (p.shipped_top ? 0 : p.dsp_dedicated) <= r.part.dsp48},
                        {"part_fit_shared", r.part_term_ii > 0 && !p.shipped_top && design_dsp(r) + p.dsp_shared_extra <= r.part.dsp48}};
  pcg["top"] = r.pcg_top.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.pcg_top);
  pcg["priced_as"] = p.shipped_top ? "the shipped top's loops" : "the datapath sharing the S-tile engine's array (no top)";
  pcg["uram"] = p.uram;
  pcg["top_dsp"] = r.pcg_top_dsp;  // the part's PCG top, in design_dsp whether or not this problem fits it
  nlohmann::json j = {{"kind", r.s_solve_model}, {"pcg", pcg}, {"device", device_json(r.backend, r.pcg_use)}};
  if (r.s_solve_model == "pcg") {
    j["cg_iterations_per_step"] = r.cg_iterations_per_step;
    j["pcg"]["solve_cycles"] = p.solve_cycles(r.cg_iterations_per_step);
  }
  return j;
}

}  // namespace

namespace {
// Where a device step ran; on a shipped top, its calls per step and their transfers.
nlohmann::json device_json(const std::string& backend, const TopUse& u) {
  nlohmann::json d = {{"backend", backend}};
  if (u.top.empty()) {
    d["top"] = nullptr;
    return d;
  }
  d["top"] = u.top;
  d["calls_per_step"] = u.calls;
  d["to_device_bytes_per_step"] = u.to_device_bytes;
  d["from_device_bytes_per_step"] = u.from_device_bytes;
  d["transfer_ms_per_step"] = u.transfer_ms;
  d["call_overhead_ms_per_step"] = u.call_overhead_ms;
  return d;
}

// The link over all the device steps of one LM step: what the host sends and receives through the shipped
// tops, its modeled time and the calls' overhead (calls one after another, as the device layer makes them:
// no transfer overlaps a kernel). Null on the template backend.
nlohmann::json link_json(const BaResult& r) {
  const TopUse* uses[] = {&r.jacobian_use, &r.camera_blocks_use, &r.point_blocks_use, &r.v_inverse_use,
                          &r.y_use,        &r.s_tile_use,        &r.e_rhs_use,        &r.back_sub_use,
                          &r.pcg_use};
  TopUse all;
  for (const TopUse* u : uses) {
    all.calls += u->calls;
    all.to_device_bytes += u->to_device_bytes;
    all.from_device_bytes += u->from_device_bytes;
    all.transfer_ms += u->transfer_ms;
    all.call_overhead_ms += u->call_overhead_ms;
  }
  if (all.calls == 0) return nullptr;
  return {{"backend", r.backend},
          {"calls_per_step", all.calls},
          {"to_device_bytes_per_step", all.to_device_bytes},
          {"from_device_bytes_per_step", all.from_device_bytes},
          {"transfer_ms_per_step", all.transfer_ms},
          {"call_overhead_ms_per_step", all.call_overhead_ms},
          {"kept_on_board", r.kept_on_board ? "the Jacobian records, W and Y" : "nothing (the board cannot hold them)"},
          {"link", std::string("the ") + r.part.board + "'s " + r.part.host_link + " (hls/fpu/memory_model.hpp)"}};
}
}  // namespace

std::vector<std::string> steps_over_bram(const BaResult& r) {
  std::vector<std::string> over;
  for (const StepModel& s : r.hw_model)
    if (s.step != "total" && s.bram18k > r.part.bram18k) over.push_back(s.step);
  return over;
}

int design_dsp(const BaResult& r) {
  return r.part_term_ii > 0 ? r.part_dsp + r.part_jacobian_dsp + r.tops_beside_engine_dsp + r.pcg_top_dsp : 0;
}

bool model_fits_part(const BaResult& r) {
  return r.part_term_ii > 0 && r.s_tile_calls_problem.empty() && design_dsp(r) <= r.part.dsp48 &&
         r.bram18k_design <= r.part.bram18k && r.uram_design <= r.part.uram && r.device_bytes <= r.part.external_bytes;
}

std::string part_fit_line(const BaResult& r) {
  const std::string part = r.part.part;
  const std::vector<std::string> over = steps_over_bram(r);
  std::string bram = "buffers of every step " + std::to_string(r.bram18k_design) + " of " +
                     std::to_string(r.part.bram18k) + " BRAM18K";
  if (!over.empty()) {
    bram += " (over in";
    for (const std::string& s : over) bram += " " + s;
    bram += ")";
  }
  std::string out = "full-rate S-tile engine " + std::to_string(r.s_engine_dsp) + " DSP " +
                    (r.s_engine_dsp <= r.part.dsp48 ? "fits" : "does not fit") + " the " + part + "'s " +
                    std::to_string(r.part.dsp48) + "; ";
  out += "beside the camera-block, point-block, V*^-1, Y, e and back-substitution tops (" +
         std::to_string(r.tops_beside_engine_dsp) + " DSP" +
         (r.pcg_top.empty() ? std::string("; the reduced solve has no top on this part")
                            : "; and the PCG top, " + std::to_string(r.pcg_top_dsp) + " DSP and " +
                                  std::to_string(r.uram_design) + " URAM") +
         ") ";
  if (r.part_term_ii > 0) {
    out += "the shipped TermII " + std::to_string(r.part_term_ii) + " variant " + std::to_string(r.part_dsp) +
           " DSP and the linearisation at II " + std::to_string(r.part_jacobian_ii) + " (" +
           std::to_string(r.part_jacobian_dsp) + " DSP) make " + std::to_string(design_dsp(r)) + "; ";
    if (r.part_best_pair >= 0) {
      const BaResult::DesignPair& b = r.part_pairs[static_cast<std::size_t>(r.part_best_pair)];
      const long shipped = r.part_engine_cycles + r.part_jacobian_cycles;
      if (b.cycles < shipped) {
        char gain[32];
        std::snprintf(gain, sizeof gain, "%.1f", 100.0 * static_cast<double>(shipped - b.cycles) / static_cast<double>(shipped));
        out += "for this problem alone TermII " + std::to_string(b.term_ii) + " beside II " +
               std::to_string(b.jacobian_ii) + " would take " + gain + " % fewer cycles in those two steps (no such tops are shipped); ";
      }
    }
  } else {
    out += "no engine variant of the shipped S-tile top is modeled; ";
  }
  char ddr[200];
  std::snprintf(ddr, sizeof ddr, "; the tops' arrays%s %.0f of %.0f MiB of %s",
                r.device_resident ? " and the records, W and Y kept on the board" : "",
                static_cast<double>(r.device_bytes) / (1 << 20), static_cast<double>(r.part.external_bytes) / (1 << 20),
                r.part.memory);
  out += bram + ddr + (r.device_bytes > r.part.external_bytes ? " (over)" : "") + ": ";
  if (!r.s_tile_calls_problem.empty()) out += "no S-tile calls priced (" + r.s_tile_calls_problem + "); ";
  out += model_fits_part(r) ? "the TermII " + std::to_string(r.part_term_ii) + " design fits"
                            : "NO variant fits, so no modeled time here is of hardware that fits the part";
  return out;
}

ModeledRun modeled_run(const BaResult& r) {
  ModeledRun run;
  long blocks = 0;
  for (const StepModel& s : r.hw_model)
    if (s.step == sba::sba_step_name(sba::kStepCameraBlocks) || s.step == sba::sba_step_name(sba::kStepPointBlocks))
      blocks += s.cycles;
  run.cycles = r.part_jacobian_cycles + blocks;
  for (const IterationRecord& it : r.log) {
    ++run.steps;
    if (it.accepted) {
      ++run.accepted;
      run.cycles += r.part_total_cycles;
    } else if (it.solve_failed) {
      ++run.failed_solves;
      run.cycles += r.part_total_cycles - blocks - r.part_jacobian_cycles;
    } else {
      ++run.rejected;
      run.cycles += r.part_total_cycles - blocks;
    }
  }
  run.ms = r.clock_mhz > 0 ? run.cycles / (r.clock_mhz * 1e3) : 0.0;
  run.converged = r.status == BaStatus::kConvergedFunction || r.status == BaStatus::kConvergedGradient ||
                  r.status == BaStatus::kConvergedParameter;
  return run;
}

nlohmann::json hw_model_json(const BaResult& r) {
  nlohmann::json steps = nlohmann::json::object();
  for (const auto& s : r.hw_model)
    steps[s.step] = {{"cycles", s.cycles},           {"ms", s.ms},
                     {"compute_cycles", s.compute_cycles}, {"port_cycles", s.port_cycles},
                     {"dram_cycles", s.dram_cycles}, {"bram18k", s.bram18k},
                     {"bound", s.bandwidth_bound ? "bandwidth" : "compute"}};
  nlohmann::json pairs = nlohmann::json::array();
  for (const BaResult::DesignPair& p : r.part_pairs)
    pairs.push_back({{"jacobian_ii", p.jacobian_ii}, {"term_ii", p.term_ii}, {"dsp_estimate", p.dsp}, {"cycles", p.cycles}});
  const ModeledRun run = modeled_run(r);
  return {{"clock_mhz", r.clock_mhz},
                   {"per_iteration", steps},
                   {"run",
                    {{"steps", run.steps},
                     {"accepted", run.accepted},
                     {"rejected", run.rejected},
                     {"failed_solves", run.failed_solves},
                     {"cycles", run.cycles},
                     // No time for a design the part cannot hold (fit.fits says why).
                     {"ms", model_fits_part(r) ? nlohmann::json(run.ms) : nlohmann::json(nullptr)},
                     {"converged", run.converged}}},
                   {"s_engine",
                    {{"pairs", r.pairs},
                     {"terms", r.terms},
                     {"cycles", r.s_engine_cycles},
                     {"compute_cycles", r.s_engine_compute_cycles},
                     {"useful_macs", r.s_useful_macs},
                     {"mac_utilisation", r.mac_utilisation},
                     {"dsp_estimate", r.s_engine_dsp},
                     {"dram_bytes", r.s_engine_dram_bytes},
                     {"dram_lower_bound_bytes", r.s_tile_dram_lower_bound},
                     {"dram_bytes_over_bound", r.s_tile_dram_lower_bound > 0
                                                   ? static_cast<double>(r.s_engine_dram_bytes) / r.s_tile_dram_lower_bound
                                                   : 0.0},
                     {"part_fit",
                      {{"term_ii", r.part_term_ii},
                       {"dsp_estimate", r.part_dsp},
                       {"cycles", r.part_engine_cycles},
                       {"mac_utilisation", r.part_mac_utilisation},
                       {"iteration_cycles", r.part_total_cycles},
                       {"balanced_term_ii", r.part_balanced_term_ii},
                       {"balanced_dsp_estimate", r.part_balanced_dsp}}},
                     {"device", device_json(r.backend, r.s_tile_use)}}},
                   {"jacobian",
                    {{"dsp_estimate", r.jacobian_dsp},
                     {"part_fit",
                      {{"ii", r.part_jacobian_ii}, {"dsp_estimate", r.part_jacobian_dsp}, {"cycles", r.part_jacobian_cycles}}},
                     {"device", device_json(r.backend, r.jacobian_use)}}},
                   {"camera_blocks",
                    {{"dsp_estimate", r.camera_blocks_dsp}, {"device", device_json(r.backend, r.camera_blocks_use)}}},
                   {"point_blocks",
                    {{"dsp_estimate", r.point_blocks_dsp}, {"device", device_json(r.backend, r.point_blocks_use)}}},
                   {"v_inverse", {{"dsp_estimate", r.v_inverse_dsp}, {"device", device_json(r.backend, r.v_inverse_use)}}},
                   {"y_blocks", {{"dsp_estimate", r.y_blocks_dsp}, {"device", device_json(r.backend, r.y_use)}}},
                   {"e_rhs", {{"dsp_estimate", r.e_rhs_dsp}, {"device", device_json(r.backend, r.e_rhs_use)}}},
                   {"back_substitution",
                    {{"dsp_estimate", r.back_sub_dsp},
                     {"device", device_json(r.backend, r.back_sub_use)}}},
                   {"memory",
                    {{"part", std::string(r.part.board) + ": " + r.part.memory},
                     {"peak_bytes_per_second", r.part.peak_bytes_per_second},
                     {"channels", r.part.memory_channels},
                     {"sequential_efficiency", r.part.efficiency},
                     {"gather_efficiency", r.part.gather_efficiency},
                     {"axi_word_bits", lmhls::Kc705Memory::kMaxAxiWordBits},
                     {"bram18k_budget", r.part.bram18k},
                     {"bram18k_design", r.bram18k_design}}},
                   {"s_solve_model", s_solve_json(r)},
                   {"link", link_json(r)},
                   {"fit",
                    {{"part", r.part.part},
                     {"board", r.part.name},
                     {"dsp_budget", r.part.dsp48},
                     {"bram18k_budget", r.part.bram18k},
                     {"uram_budget", r.part.uram},
                     {"uram_design", r.uram_design},
                     {"full_rate_engine_dsp", r.s_engine_dsp},
                     {"fitting_term_ii", r.part_term_ii},
                     {"fitting_engine_dsp", r.part_dsp},
                     {"fitting_jacobian_ii", r.part_jacobian_ii},
                     {"fitting_jacobian_dsp", r.part_jacobian_dsp},
                     {"pairs", pairs},
                     {"best_pair", r.part_best_pair},
                     {"tops_beside_engine_dsp", r.tops_beside_engine_dsp},
                     {"design_dsp", design_dsp(r)},
                     {"s_tile_calls", r.s_tile_calls},
                     {"s_tile_calls_problem", r.s_tile_calls_problem},
                     {"bram18k_design", r.bram18k_design},
                     {"ddr_bytes", r.device_bytes},
                     {"ddr_resident", r.device_resident},
                     {"ddr_resident_bytes", r.device_resident_bytes},
                     {"ddr_budget_bytes", r.part.external_bytes},
                     {"steps_over_bram18k_budget", steps_over_bram(r)},
                     {"fits", model_fits_part(r)},
                     {"summary", part_fit_line(r)}}},
                   {"note", std::string("per step: the larger of compute and memory (m_axi bundles, DRAM) terms, "
                                        "hls/sba/sba_cycle_model.hpp; ") +
                                (r.s_solve_model == "pcg"
                                     ? std::string("s_solve models the PCG datapath (pcg_cycle_model.hpp) at this run's CG "
                                                   "iterations") +
                                           (r.solver == "matrix-free"
                                                ? "; the host solved matrix-free, the model prices the explicit design "
                                                  "(S tiles, then PCG on them): the matrix-free product has no hardware "
                                                  "model"
                                                : "")
                                     : "s_solve models the dense Cholesky kernel hls/sba/s_solve.hpp (the solver that ran, "
                                       "if not pcg, has no hardware model); s_solve_model.pcg gives one CG iteration")}};
}

nlohmann::json summary_json(const BaResult& r, const BalProblem& p, const BaSettings& set, SummaryFields fields) {
  const bool full = fields == SummaryFields::kFull;
  nlohmann::json j;
  j[full ? "cameras" : "images"] = p.num_cameras;
  j["points"] = p.num_points;
  j["observations"] = p.num_observations;
  j["initial_cost"] = r.initial_cost;
  j["final_cost"] = r.final_cost;
  if (!r.precision_warning.empty()) j["precision_warning"] = r.precision_warning;
  j["iterations"] = r.iterations;
  j["status"] = status_name(r.status);
  j["time_s"] = r.time_s;
  j["solver"] = r.solver;
  j["linear_iterations"] = r.linear_iterations;
  j["precision"] = set.precision;
  j["jacobian"] = set.jacobian;
  j["loss"] = set.loss;
  if (set.loss != "none") j["loss_scale_px"] = set.loss_scale;
  if (!full) return j;
  j["successful_iterations"] = r.successful;
  // The cost after each LM step (the current point's: a rejected step leaves it), as the text log prints it.
  nlohmann::json costs = nlohmann::json::array();
  for (const IterationRecord& it : r.log) costs.push_back(it.cost);
  j["cost_per_iteration"] = costs;
  int failed = 0;
  for (const IterationRecord& it : r.log) failed += it.solve_failed ? 1 : 0;
  j["failed_solves"] = failed;
  j["setup_time_s"] = r.setup_time_s;
  j["time_per_iteration_s"] = r.iterations > 0 ? (r.time_s - r.setup_time_s) / r.iterations : 0.0;
  j["solver_reason"] = r.solver_reason;
  j["threads"] = r.threads;
  j["peak_rss_mb"] = r.peak_rss_mb;
  j["hw_model"] = hw_model_json(r);
  nlohmann::json host = nlohmann::json::object();
  for (const auto& [name, t] : r.host_step_time_s) host[name] = t;
  j["host_step_time_s"] = host;
  return j;
}

std::string rejection_note(const IterationRecord& r) {
  if (r.accepted) return "";
  return r.solve_failed ? "  (rejected: no step, the reduced system is not positive definite)" : "  (rejected)";
}

}  // namespace ba
}  // namespace lmhls
