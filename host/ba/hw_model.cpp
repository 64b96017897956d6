// The hardware model of an adjustment (hw_model.hpp).
#include "host/ba/hw_model.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/pcg_cycle_model.hpp"
#include "hls/sba/sba_cycle_model.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/pcg_top.hpp"
#include "host/device/s_tile_top.hpp"

namespace lmhls::ba {
namespace {

// The S-tile engine sharing its multipliers over II clocks per term, its S tiles in `calls`: the one step
// of the iteration's model that depends on II (the other steps are the full model's, rep).
struct EngineVariant {
  long cycles = 0;  // the S-tile step's modeled cycles
  int dsp = 0;
  long total = 0;   // the iteration's modeled cycles with this engine
  double mac_utilisation = 0;
};

template <class Fpu, class Mem, int II>
EngineVariant variant(const Visibility& vis, const sba::STileCalls& calls, const sba::SbaCycleReport& rep) {
  long compute_only = 0;
  const StepCost c = sba::s_tile_engine_cost<Fpu, sba::kSTileFoldWidth, II, Mem>(
      vis.m, vis.cam_ptr.data(), vis.num_pairs(), vis.pair_ptr.data(), &compute_only, calls);
  EngineVariant v;
  v.cycles = c.cycles;
  v.dsp = sba::s_tile_engine_dsp<Fpu, sba::kSTileFoldWidth, II>();
  v.total = rep.steps.total() - rep.steps.cycles[sba::kStepSTiles] + c.cycles;
  v.mac_utilisation = c.cycles > 0 ? static_cast<double>(rep.useful_macs) /
                                         (static_cast<double>(sba::s_tile_mac_units<II>()) * c.cycles)
                                   : 0.0;
  return v;
}

// The linearisation sharing its operators over II clocks per observation: its step's cycles and DSP48.
struct JacobianVariant {
  int ii = 0;
  long cycles = 0;
  int dsp = 0;
};

template <class Fpu, class Mem>
JacobianVariant jacobian_variant(const Visibility& vis, int ii) {
  JacobianVariant v;
  v.ii = ii;
  v.cycles = sba::jacobian_packed_cost<Fpu, Mem>(vis.m, vis.cam_ptr.data(), ii).cycles;
  v.dsp = sba::jacobian_dsp<Fpu>(ii);
  return v;
}

// Engine variants TermII 1 .. kEngineVariants: enough sharing for an engine to fit beside the other
// shipped tops in both precisions (PartFit.TheShippedEngineTopsAreTheVariantsThatFit). Each is a template
// instance; the tables give their DSP48 and their pricing by TermII - 1.
constexpr int kEngineVariants = 48;
using EngineVariantFn = EngineVariant (*)(const Visibility&, const sba::STileCalls&, const sba::SbaCycleReport&);

template <class Fpu, class Mem, int... K>
std::array<EngineVariantFn, sizeof...(K)> engine_variant_table(std::integer_sequence<int, K...>) {
  return {{&variant<Fpu, Mem, K + 1>...}};
}
template <class Fpu, int... K>
constexpr std::array<int, sizeof...(K)> engine_dsp_table(std::integer_sequence<int, K...>) {
  return {{sba::s_tile_engine_dsp<Fpu, sba::kSTileFoldWidth, K + 1>()...}};
}

// The calls of the shipped S-tile top of this precision (plan_s_tile_call_shapes) as the model takes them
// (sba::STileCalls): per call its first record, per record its local row, terms and row's Y blocks.
// Empty, with `why` set, when the run's terms are not listed (the matrix-free layout).
struct STileCallArrays {
  std::vector<int> first_record, record_row, record_terms, row_obs;
  int max_row_obs = 0, max_pairs = 0;  // the top's buffers (STileTop)
  sba::STileCalls view() const {
    return sba::STileCalls{first_record.empty() ? 0 : static_cast<int>(first_record.size()) - 1,
                           first_record.data(), record_row.data(), record_terms.data(), row_obs.data(),
                           max_row_obs, max_pairs};
  }
};

STileCallArrays s_tile_calls_of(const Visibility& vis, bool single, device::Part part, std::string& why) {
  STileCallArrays a;
  if (vis.num_pairs() == 0) return a;
  if (vis.term_w.empty()) {
    why = "the run listed no S-tile terms (the matrix-free layout), so its S tiles were not cut into the top's calls";
    return a;
  }
  const device::STileLayout layout{vis.m, vis.cam_ptr, vis.pair_cam, vis.pair_ptr, vis.term_y, vis.term_w};
  const device::STileTop& top = device::s_tile_top_for(single, part);
  a.max_row_obs = top.max_row_obs;
  a.max_pairs = top.max_pairs;
  for (const device::STileCallPlan& c : device::plan_s_tile_call_shapes(top, layout)) {
    a.first_record.push_back(static_cast<int>(a.record_row.size()));
    for (const sba::STilePair& r : c.pairs) {
      a.record_row.push_back(r.j);
      a.record_terms.push_back(r.term_end - r.term_begin);
      a.row_obs.push_back(r.y_count);
    }
  }
  a.first_record.push_back(static_cast<int>(a.record_row.size()));
  return a;
}

template <class T, class Mem>
void fill_hw_model_on(const Visibility& vis, device::Part part, BaResult& res) {
  using Fpu = Kintex7Fpu200<T>;
  res.part = device::part_spec_of<Mem>();
  res.s_solve_model = "dense_cholesky";
  const STileCallArrays call_arrays = s_tile_calls_of(vis, sizeof(T) == 4, part, res.s_tile_calls_problem);
  const sba::STileCalls calls = call_arrays.view();
  res.s_tile_calls = calls.count;
  const sba::SbaCycleReport rep = sba::sba_iteration_cycles<Fpu, sba::kSTileFoldWidth, 1, Mem>(
      vis.m, vis.n, vis.cam_ptr.data(), vis.point_ptr.data(), vis.num_pairs(), vis.pair_ptr.data(), calls);
  // The PCG solve (when the run uses it, model_pcg_solve) takes the place of the dense solve; it may keep
  // on chip what the other steps' buffers leave of the part.
  const long others = rep.bram18k_design - rep.cost[sba::kStepSSolve].bram18k;
  // Where the part's design has a PCG top (the U55C's), the solve is priced as that top's loops when the
  // problem fits it (its cameras on chip, its tiles within its port); elsewhere as the datapath sharing the
  // S-tile engine's array, which no top implements (the note says so).
  const device::PcgTop* pcg_top = device::pcg_top_or_null(sizeof(T) == 4, part);
  if (pcg_top) {
    res.pcg_top = pcg_top->name;
    res.pcg_top_dsp = sba::pcg_top_dsp<T, Fpu>();
    res.uram_design = sba::pcg_top_uram_blocks(pcg_top->max_cameras);
  }
  if (pcg_top && vis.m <= pcg_top->max_cameras && vis.num_pairs() <= pcg_top->max_pairs)
    res.pcg_model = sba::pcg_top_cycles<T, Fpu, Mem>(vis.m, vis.num_pairs(), pcg_top->max_cameras);
  else
    res.pcg_model = sba::pcg_cycles<T, Fpu, Mem>(vis.m, vis.num_pairs(), std::max(0L, Mem::kBram18kBlocks - others));
  res.clock_mhz = Fpu::kClockMHz;
  for (int s = 0; s < sba::kSbaSteps; ++s) {
    const StepCost& c = rep.cost[s];
    res.hw_model.push_back({rep.name[s], rep.steps.cycles[s], rep.steps.cycles[s] / (Fpu::kClockMHz * 1e3),
                            c.compute_cycles, c.port_cycles, c.dram_cycles, c.bram18k, c.bandwidth_bound()});
  }
  StepModel total{"total", rep.steps.total(), rep.steps.total() / (Fpu::kClockMHz * 1e3)};
  for (int s = 0; s < sba::kSbaSteps; ++s) total.compute_cycles += rep.cost[s].compute_cycles;
  total.bram18k = rep.bram18k_design;
  total.bandwidth_bound = total.cycles > total.compute_cycles;
  res.hw_model.push_back(total);
  res.bram18k_design = rep.bram18k_design;
  const device::SbaDesignMemory memory =
      device::sba_design_memory(sizeof(T) == 4, part, static_cast<long>(vis.nnz), Mem::kExternalMemoryBytes,
                                device::resident_ranges(res.part));
  res.device_bytes = memory.total();
  res.device_resident = memory.resident;
  res.device_resident_bytes = memory.resident_bytes;
  res.mac_utilisation = rep.mac_utilisation;
  res.s_engine_cycles = rep.steps.cycles[sba::kStepSTiles];
  res.s_engine_dram_bytes = rep.cost[sba::kStepSTiles].bytes;
  res.s_tile_dram_lower_bound = sba::s_tile_dram_lower_bound<T>(vis.m, vis.cam_ptr.data(), vis.num_pairs());
  res.s_engine_compute_cycles = rep.engine_cycles;
  res.s_useful_macs = rep.useful_macs;
  res.s_engine_dsp = rep.engine_dsp;
  res.back_sub_dsp = sba::back_sub_dsp<Fpu>();
  res.e_rhs_dsp = sba::e_rhs_dsp<Fpu>();
  res.y_blocks_dsp = sba::y_blocks_dsp<Fpu>();
  res.v_inverse_dsp = sba::v_inverse_dsp<Fpu>();
  res.camera_blocks_dsp = sba::camera_blocks_dsp<Fpu>();
  res.point_blocks_dsp = sba::point_blocks_dsp<Fpu>();
  res.jacobian_dsp = sba::jacobian_dsp<Fpu>();
  res.tops_beside_engine_dsp = sba::tops_beside_engine_dsp<Fpu>();
  const int budget = Mem::kDsp48Slices - res.tops_beside_engine_dsp - res.pcg_top_dsp;
  // The engine shares its multipliers TermII ways: its DSP48 fall and its cycles rise with TermII (the
  // compute term grows, the memory terms stay), so beside a given linearisation variant the fastest engine
  // that fits is the smallest TermII within the DSP left. The search weighs, per linearisation variant (the
  // memory's pace and 2, 4 and 8 times as many ways: multiples of its record's words, as its top requires),
  // that engine: the pairs, and the best of them for this problem (what a design for it alone would take).
  // The design the report prices is the shipped pair, the tops that exist (chosen over banded and collection
  // problems: PartFit.TheShippedTopsAreThePairOfLeastRegret). Each engine variant is priced at most once.
  static const std::array<EngineVariantFn, kEngineVariants> price =
      engine_variant_table<Fpu, Mem>(std::make_integer_sequence<int, kEngineVariants>());
  static constexpr std::array<int, kEngineVariants> engine_dsp =
      engine_dsp_table<Fpu>(std::make_integer_sequence<int, kEngineVariants>());
  std::map<int, EngineVariant> priced;
  const auto engine = [&](int k) -> const EngineVariant& {
    auto it = priced.find(k);
    if (it == priced.end()) it = priced.emplace(k, price[static_cast<std::size_t>(k)](vis, calls, rep)).first;
    return it->second;
  };
  // The shipped design evaluates and linearises in one pass per LM step (jacobian_records.hpp says why): the
  // linearisation top's pass takes the place of both the projection and the Jacobian of the per-step list.
  const long jacobian_full = rep.steps.cycles[sba::kStepJacobian] + rep.steps.cycles[sba::kStepProjection];
  constexpr int P = sba::JacobianWords<T>::kPacedII;
  long best = -1;
  // An engine faster than one term per W block's words would ask the W bundle for more than one word a
  // clock, which no top may declare (check_hls_ports.py): the search starts at TermII = those words (2 in
  // float, 4 in double). On the KC705 the DSP48 bind far above that; on the U55C it is the bound.
  constexpr int kFirstShippable = sba::STileWords<T>::kBlock - 1;
  for (const int ii : {P, 2 * P, 4 * P, 8 * P}) {
    const JacobianVariant jv = jacobian_variant<Fpu, Mem>(vis, ii);
    int k = kFirstShippable;
    while (k < kEngineVariants && engine_dsp[static_cast<std::size_t>(k)] + jv.dsp > budget) ++k;
    if (k == kEngineVariants) continue;
    const EngineVariant& ev = engine(k);
    res.part_pairs.push_back({jv.ii, k + 1, jv.dsp + ev.dsp, jv.cycles + ev.cycles});
    if (best >= 0 && jv.cycles + ev.cycles >= best) continue;
    best = jv.cycles + ev.cycles;
    res.part_best_pair = static_cast<int>(res.part_pairs.size()) - 1;
  }
  // The shipped pair, fitting or not (design_dsp and model_fits_part say which).
  const bool single = sizeof(T) == 4;
  const int k = device::s_tile_top_for(single, part).term_ii - 1;
  if (k < 0 || k >= kEngineVariants) return;  // a shipped engine the model has no variant of: nothing priced
  const JacobianVariant jv = jacobian_variant<Fpu, Mem>(vis, device::jacobian_top_for(single, part).term_ii);
  const EngineVariant& ev = engine(k);
  res.part_term_ii = k + 1;
  res.part_dsp = ev.dsp;
  res.part_engine_cycles = ev.cycles;
  res.part_total_cycles = ev.total - jacobian_full + jv.cycles;
  res.part_mac_utilisation = ev.mac_utilisation;
  res.part_jacobian_ii = jv.ii;
  res.part_jacobian_dsp = jv.dsp;
  res.part_jacobian_cycles = jv.cycles;
  // The balanced variant: the largest TermII that fits beside the shipped linearisation with an engine
  // within 1 % of the shipped one's cycles (a bandwidth-bound engine loses nothing by sharing further),
  // found by bisection over the rising cycles.
  int lo = k, hi = kEngineVariants - 1;
  const double limit = 1.01 * static_cast<double>(res.part_engine_cycles);
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (static_cast<double>(engine(mid).cycles) <= limit)
      lo = mid;
    else
      hi = mid - 1;
  }
  res.part_balanced_term_ii = lo + 1;
  res.part_balanced_dsp = engine(lo).dsp;
}

}  // namespace

template <class T>
void fill_hw_model(const Visibility& vis, device::Part part, BaResult& res) {
  device::with_part_memory(part, [&](auto mem) { fill_hw_model_on<T, decltype(mem)>(vis, part, res); });
}

template void fill_hw_model<float>(const Visibility& vis, device::Part part, BaResult& res);
template void fill_hw_model<double>(const Visibility& vis, device::Part part, BaResult& res);

void model_pcg_solve(BaResult& res) {
  // A matrix-free run is modeled as the explicit design the hardware has (S tiles, then the PCG datapath)
  // at the run's CG iterations: both solve the same system by the same CG (ba_report's note says so).
  if ((res.solver != "pcg" && res.solver != "matrix-free") || res.iterations == 0) return;
  res.s_solve_model = "pcg";
  res.cg_iterations_per_step = static_cast<double>(res.linear_iterations) / res.iterations;
  const sba::PcgCycleReport& p = res.pcg_model;
  const double k = res.cg_iterations_per_step;
  const long cycles = p.solve_cycles(k);
  // The step's roofline terms: set-up once plus k CG iterations of the three phases.
  const auto per_solve = [&](long setup, long product, long precondition, long vectors) {
    return setup + static_cast<long>(k * static_cast<double>(product + precondition + vectors) + 0.5);
  };
  const long compute = per_solve(p.setup.compute_cycles, p.product.compute_cycles,
                                 p.precondition.compute_cycles, p.vectors.compute_cycles);
  const double mhz = res.clock_mhz;
  for (StepModel& s : res.hw_model) {
    if (s.step != sba::sba_step_name(sba::kStepSSolve)) continue;
    const long change = cycles - s.cycles;
    const long compute_change = compute - s.compute_cycles;
    s.cycles = cycles;
    s.ms = cycles / (mhz * 1e3);
    s.compute_cycles = compute;
    s.port_cycles = per_solve(p.setup.port_cycles, p.product.port_cycles, p.precondition.port_cycles,
                              p.vectors.port_cycles);
    s.dram_cycles = per_solve(p.setup.dram_cycles, p.product.dram_cycles, p.precondition.dram_cycles,
                              p.vectors.dram_cycles);
    const long bram_change = p.bram18k - s.bram18k;
    s.bram18k = p.bram18k;
    s.bandwidth_bound = cycles > compute;
    res.bram18k_design += bram_change;
    for (StepModel& t : res.hw_model)
      if (t.step == "total") {
        t.cycles += change;
        t.compute_cycles += compute_change;
        t.ms = t.cycles / (mhz * 1e3);
        t.bandwidth_bound = t.cycles > t.compute_cycles;
        t.bram18k = res.bram18k_design;
      }
    res.part_total_cycles += change;
  }
}

}  // namespace lmhls::ba
