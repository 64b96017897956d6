// Whether the modeled BA design fits the part, as the report says it: the full-rate S-tile engine against
// the variant that fits the DSP budget beside the other shipped SBA tops, and the on-chip buffers of every
// step together (one design holds them all) against the BRAM.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/pcg_cycle_model.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/s_tile_top.hpp"

namespace lmhls::ba {
namespace {

BaResult one_step(bool single) {
  SyntheticOptions o;
  o.cameras = 20;
  o.points = 400;
  BaOptions opt;
  opt.max_iterations = 1;
  opt.use_float = single;
  return bundle_adjust(make_synthetic(o).initial, opt);
}

TEST(PartFit, SmallProblemFitsWithTheSharedEngineNotTheFullRateOne) {
  const BaResult r = one_step(false);
  EXPECT_GT(r.s_engine_dsp, Kc705Memory::kDsp48Slices) << "the full-rate double engine (3537 DSP) exceeds 840";
  EXPECT_EQ(r.tops_beside_engine_dsp,
            r.camera_blocks_dsp + r.point_blocks_dsp + r.v_inverse_dsp + r.y_blocks_dsp + r.e_rhs_dsp +
                r.back_sub_dsp);
  EXPECT_EQ(design_dsp(r), r.part_dsp + r.part_jacobian_dsp + r.tops_beside_engine_dsp);
  ASSERT_GT(r.part_term_ii, 0);
  EXPECT_EQ(r.part_term_ii, 13) << "the shipped pair";
  EXPECT_EQ(r.part_jacobian_ii, 32);
  EXPECT_EQ(r.part_jacobian_dsp, 71);
  EXPECT_LE(design_dsp(r), Kc705Memory::kDsp48Slices);
  EXPECT_TRUE(model_fits_part(r));
  const nlohmann::json fit = hw_model_json(r)["fit"];
  EXPECT_TRUE(fit["fits"].get<bool>());
  EXPECT_EQ(fit["fitting_term_ii"], 13);
  EXPECT_EQ(fit["fitting_jacobian_ii"], 32);
  EXPECT_EQ(fit["pairs"].size(), 4u) << "the linearisation at 1, 2, 4 and 8 times the memory's pace";
  EXPECT_EQ(fit["design_dsp"], design_dsp(r));
  EXPECT_TRUE(fit["steps_over_bram18k_budget"].empty());
  const std::string line = part_fit_line(r);
  EXPECT_NE(line.find("does not fit"), std::string::npos) << line;
  EXPECT_NE(line.find("the shipped TermII 13 variant 293 DSP and the linearisation at II 32 (71 DSP) make 837"),
            std::string::npos)
      << line;
  // On this small banded problem the pair the search prefers is another one, and the line says by how much.
  const BaResult::DesignPair& best = r.part_pairs.at(static_cast<std::size_t>(r.part_best_pair));
  EXPECT_EQ(best.term_ii, 17);
  EXPECT_EQ(best.jacobian_ii, 16);
  EXPECT_NE(line.find("for this problem alone TermII 17 beside II 16 would take"), std::string::npos) << line;
  EXPECT_NE(line.find("TermII 13 design fits"), std::string::npos) << line;
}

// The PCG solve, which has no top, keeps on chip only what the other steps' buffers leave of the part: a
// 49-camera problem whose every camera pair shares points (S of 1225 tiles, as Ladybug's) would keep S on
// chip under a fixed half of the part (445 BRAM18K), over the part beside the tops' buffers; it streams S
// from DDR3 instead, and the design fits.
TEST(PartFit, ThePcgSolveTakesOnlyTheBramTheOtherStepsLeave) {
  SyntheticOptions o;
  o.cameras = 49;
  o.points = 2000;
  o.min_views = 49;
  o.max_views = 49;
  BaOptions opt;
  opt.max_iterations = 2;
  opt.solver = SolverKind::kPcg;
  const BaResult r = bundle_adjust(make_synthetic(o).initial, opt);
  ASSERT_EQ(r.s_solve_model, "pcg");
  const long others = r.bram18k_design - r.pcg_model.bram18k;
  EXPECT_LE(r.pcg_model.bram18k, Kc705Memory::kBram18kBlocks - others);
  EXPECT_LE(r.bram18k_design, Kc705Memory::kBram18kBlocks);
  const sba::PcgCycleReport half = sba::pcg_cycles<double>(49, 49 * 50 / 2);
  EXPECT_TRUE(half.s_on_chip) << "under the fixed share S would be on chip";
  EXPECT_GT(others + half.bram18k, Kc705Memory::kBram18kBlocks) << "and the design over the part";
  EXPECT_FALSE(r.pcg_model.s_on_chip);
  EXPECT_TRUE(model_fits_part(r)) << part_fit_line(r);
}

// The tops of one design share the part: an engine that fits alone (713 of 840) does not fit beside
// 213 DSP of other tops and a 40-DSP linearisation, which the report said it did when it counted the engine
// only.
// The model prices the S tiles in the shipped top's calls, a camera of more observations than the top's
// 2048-observation row buffer cut into chunks; a matrix-free run, which lists no S-tile terms, gets no plan
// and no design, and the line says why.
TEST(PartFit, TheSTilesArePricedInTheTopsCalls) {
  SyntheticOptions o;
  o.cameras = 3;
  o.points = 2200;
  o.min_views = 3;
  o.max_views = 3;  // every camera sees all 2200 points
  BaOptions opt;
  opt.max_iterations = 1;
  opt.solver = SolverKind::kPcg;  // S tiles listed, the solve priced as the PCG datapath
  const BaResult chunked = bundle_adjust(make_synthetic(o).initial, opt);
  EXPECT_EQ(chunked.s_tile_calls, 1);
  EXPECT_TRUE(chunked.s_tile_calls_problem.empty()) << chunked.s_tile_calls_problem;
  EXPECT_TRUE(model_fits_part(chunked)) << part_fit_line(chunked);
  o.cameras = 200;
  o.points = 2000;
  o.max_views = 4;
  const BaResult cut = bundle_adjust(make_synthetic(o).initial, opt);
  EXPECT_GT(cut.s_tile_calls, 1) << "200 cameras in calls of at most 64";
  EXPECT_TRUE(model_fits_part(cut)) << part_fit_line(cut);
  opt.solver = SolverKind::kMatrixFree;
  const BaResult matrix_free = bundle_adjust(make_synthetic(o).initial, opt);
  EXPECT_EQ(matrix_free.s_tile_calls, 0);
  EXPECT_FALSE(model_fits_part(matrix_free));
  EXPECT_NE(part_fit_line(matrix_free).find("no S-tile calls priced (the run listed no S-tile terms"),
            std::string::npos)
      << part_fit_line(matrix_free);
}

// Steps each within the BRAM but over it together do not fit: one design holds all their buffers.
// The run on the shipped design: the start's evaluation and linearisation, then per step the shipped
// iteration, less the camera and point blocks for a rejected step and less the evaluation too for a failed
// solve; a time to the solution only when the run converged, and no time for a design that does not fit.
TEST(PartFit, TheModeledRunPricesEachStepByWhatItRan) {
  BaResult r;
  r.clock_mhz = 200;
  r.part_total_cycles = 10000;
  r.part_jacobian_cycles = 1500;
  r.hw_model = {{"camera_blocks", 700}, {"point_blocks", 300}, {"s_tiles", 5000}, {"total", 9000}};
  r.log.resize(4);
  r.log[0].accepted = true;
  r.log[2].solve_failed = true;
  r.log[3].accepted = true;
  r.status = BaStatus::kMaxIterations;
  const ModeledRun run = modeled_run(r);
  EXPECT_EQ(run.steps, 4);
  EXPECT_EQ(run.accepted, 2);
  EXPECT_EQ(run.rejected, 1);
  EXPECT_EQ(run.failed_solves, 1);
  EXPECT_EQ(run.cycles, (1500 + 1000) + 2 * 10000 + (10000 - 1000) + (10000 - 1000 - 1500));
  EXPECT_DOUBLE_EQ(run.ms, run.cycles / 200e3);
  EXPECT_FALSE(run.converged);
  r.status = BaStatus::kConvergedFunction;
  EXPECT_TRUE(modeled_run(r).converged);
  // A design the part cannot hold gets no time in the report.
  r.bram18k_design = 100000;
  ASSERT_FALSE(model_fits_part(r));
  EXPECT_TRUE(hw_model_json(r)["run"]["ms"].is_null());
  // A real run whose design fits: its time, one step of the shipped design and the start.
  const BaResult d = one_step(false);
  ASSERT_TRUE(model_fits_part(d));
  ASSERT_EQ(d.log.size(), 1u);
  EXPECT_EQ(hw_model_json(d)["run"]["ms"].get<double>(), modeled_run(d).ms);
  EXPECT_EQ(modeled_run(d).steps, 1);
}

TEST(PartFit, BuffersThatFitStepByStepButNotTogetherDoNotFit) {
  BaResult r;
  r.s_engine_dsp = 3537;
  r.part_term_ii = 11;
  r.part_dsp = 349;
  r.tops_beside_engine_dsp = 473;
  r.hw_model = {{"s_tiles", 100, 0.5, 0, 0, 0, 600, false}, {"s_solve", 10, 0.05, 0, 0, 0, 400, false},
                {"total", 110, 0.55, 0, 0, 0, 1000, false}};
  r.bram18k_design = 1000;
  EXPECT_TRUE(steps_over_bram(r).empty());
  EXPECT_FALSE(model_fits_part(r));
  const std::string line = part_fit_line(r);
  EXPECT_NE(line.find("buffers of every step 1000 of 890 BRAM18K"), std::string::npos) << line;
  EXPECT_NE(line.find("NO variant fits"), std::string::npos) << line;
}

// URAM counts against the part as DSP48 and BRAM do: the U55C's PCG top's 135 blocks fit its 864, and a
// design of more URAM than the part has does not fit, whatever its DSP48 and BRAM.
TEST(PartFit, ADesignOfMoreUramThanThePartHasDoesNotFit) {
  BaResult r;
  r.part = device::part_spec(device::Part::kU55c);
  r.s_engine_dsp = 3537;
  r.part_term_ii = 4;
  r.part_dsp = 908;
  r.part_jacobian_ii = 8;
  r.part_jacobian_dsp = 241;
  r.tops_beside_engine_dsp = 473;
  r.pcg_top = "sba_pcg_double_c10240";
  r.pcg_top_dsp = 544;
  r.hw_model = {{"total", 110, 0.55, 0, 0, 0, 700, false}};
  r.bram18k_design = 700;
  r.uram_design = 135;
  EXPECT_EQ(design_dsp(r), 908 + 241 + 473 + 544) << "the PCG top is in the design's DSP48";
  EXPECT_TRUE(model_fits_part(r)) << part_fit_line(r);
  EXPECT_NE(part_fit_line(r).find("and the PCG top, 544 DSP and 135 URAM"), std::string::npos) << part_fit_line(r);
  r.uram_design = r.part.uram + 1;
  EXPECT_FALSE(model_fits_part(r));
}

TEST(PartFit, AnEngineThatFitsAloneDoesNotFitBesideTheOtherTops) {
  BaResult r;
  r.s_engine_dsp = 3537;
  r.part_term_ii = 5;
  r.part_dsp = 713;
  r.part_jacobian_ii = 8;
  r.part_jacobian_dsp = 40;
  r.tops_beside_engine_dsp = 213;
  r.hw_model = {{"total", 110, 0.55, 0, 0, 0, 100, false}};
  r.bram18k_design = 100;
  EXPECT_EQ(design_dsp(r), 966);
  EXPECT_FALSE(model_fits_part(r));
  const std::string line = part_fit_line(r);
  EXPECT_NE(line.find("the linearisation at II 8 (40 DSP) make 966"), std::string::npos) << line;
  EXPECT_EQ(line.find("for this problem alone"), std::string::npos) << "no pairs weighed, none named";
  EXPECT_NE(line.find("NO variant fits"), std::string::npos) << line;
}

// The shipped S-tile and linearisation tops are the pair the report prices, chosen by a stated rule: a
// model figure of a variant that is not shipped would be of hardware that does not exist. The best pair
// depends on the problem (the engine's terms per observation), so the tops are the pair of least regret:
// the pair whose modeled cycles are worst least far above each problem's best, over a video-like banded
// problem and a photo collection (the ratios are those of 500 and 3000 cameras to two decimals).
BaResult model_only(VisibilityKind kind, int cameras, bool single, device::Part part = device::Part::kKc705) {
  SyntheticOptions o;
  o.visibility = kind;
  o.cameras = cameras;
  o.points = 100 * cameras;
  o.seed = static_cast<std::uint64_t>(cameras);
  BaOptions opt;
  opt.max_iterations = 0;
  opt.solver = SolverKind::kSparse;
  opt.use_float = single;
  opt.device.part = part;
  return bundle_adjust(make_synthetic(o).initial, opt);
}

// Every pair the search weighs is one a top could declare: the engine takes at least a W block's words of
// clocks per term (one word a clock on its W bundle), on either part.
TEST(PartFit, ThePairsWeighedAreEnginesATopCouldDeclare) {
  for (const device::Part part : {device::Part::kKc705, device::Part::kU55c})
    for (const bool single : {true, false}) {
      SyntheticOptions o;
      o.visibility = VisibilityKind::kCollection;
      o.cameras = 100;
      o.points = 10000;
      o.seed = 100;
      BaOptions opt;
      opt.max_iterations = 0;
      opt.solver = SolverKind::kSparse;
      opt.use_float = single;
      opt.device.part = part;
      const BaResult r = bundle_adjust(make_synthetic(o).initial, opt);
      ASSERT_FALSE(r.part_pairs.empty());
      const int words = single ? sba::STileWords<float>::kBlock : sba::STileWords<double>::kBlock;
      for (const BaResult::DesignPair& p : r.part_pairs) EXPECT_GE(p.term_ii, words) << (single ? "float" : "double");
      if (part == device::Part::kU55c)  // its DSP48 would allow the full rate: the port is what binds
        EXPECT_EQ(r.part_pairs[static_cast<std::size_t>(r.part_best_pair)].term_ii, words) << (single ? "float" : "double");
    }
}

// Per part: the U55C's design has its own S-tile and linearisation tops (parts u55c in the list).
TEST(PartFit, TheShippedTopsAreThePairOfLeastRegret) {
  for (const device::Part part : {device::Part::kKc705, device::Part::kU55c})
  for (const bool single : {true, false}) {
    SCOPED_TRACE(std::string(device::part_spec(part).name) + (single ? " float" : " double"));
    const BaResult problems[] = {model_only(VisibilityKind::kBanded, 100, single, part),
                                 model_only(VisibilityKind::kCollection, 100, single, part)};
    // Per pair (the same four linearisation variants on both), its worst ratio to a problem's best.
    std::vector<double> worst(problems[0].part_pairs.size(), 0.0);
    for (const BaResult& r : problems) {
      ASSERT_EQ(r.part_pairs.size(), worst.size());
      long best = r.part_pairs[0].cycles;
      for (const BaResult::DesignPair& p : r.part_pairs) best = std::min(best, p.cycles);
      for (std::size_t k = 0; k < worst.size(); ++k)
        worst[k] = std::max(worst[k], static_cast<double>(r.part_pairs[k].cycles) / static_cast<double>(best));
    }
    const std::size_t pick = static_cast<std::size_t>(std::min_element(worst.begin(), worst.end()) - worst.begin());
    EXPECT_EQ(device::s_tile_top_for(single, part).term_ii, problems[0].part_pairs[pick].term_ii);
    EXPECT_EQ(device::jacobian_top_for(single, part).term_ii, problems[0].part_pairs[pick].jacobian_ii);
    EXPECT_LT(worst[pick], 1.08) << "within 8 % of the best pair on either kind of problem";
  }
}

// The tops' m_axi arrays at their depths live in the board's DDR3 at once (one design of them); each top's
// sum is held to its pragmas by check_hls_ports.py. They are a fixed size, since a problem of any size is cut
// into their calls: 595 MiB in double, 316 in float, of the KC705's 1 GiB. A design whose arrays exceed
// it does not fit, whatever its DSP48 and BRAM.
// The external memory of the design: on a small problem the records, W and Y are kept on the board in place
// of the six ports' arrays (64 MiB each in double: 262144 observations of 4 words of 64 bytes; 32 MiB in
// float), on one the board cannot hold every port has its array (595 MiB in double, the fixed size).
TEST(PartFit, TheTopsArraysMustFitTheDdr3) {
  const BaResult d = one_step(false), f = one_step(true);
  EXPECT_GT(d.device_bytes, f.device_bytes) << "double words hold half the scalars";
  EXPECT_LE(d.device_bytes, Kc705Memory::kExternalMemoryBytes);
  EXPECT_EQ(hw_model_json(d)["fit"]["ddr_bytes"], d.device_bytes);
  ASSERT_TRUE(d.device_resident);
  EXPECT_EQ(hw_model_json(d)["fit"]["ddr_resident_bytes"], d.device_resident_bytes);
  for (const bool single : {false, true}) {
    const device::SbaDesignMemory full = device::sba_design_memory(single, device::Part::kKc705, 5000000, Kc705Memory::kExternalMemoryBytes),
                                  kept = device::sba_design_memory(single, device::Part::kKc705, 1000, Kc705Memory::kExternalMemoryBytes);
    ASSERT_FALSE(full.resident);
    ASSERT_TRUE(kept.resident);
    EXPECT_EQ(full.tops_bytes - kept.tops_bytes, 6L * (single ? 32 : 64) << 20);
  }
  EXPECT_NEAR(static_cast<double>(device::sba_design_memory(false, device::Part::kKc705, 5000000, Kc705Memory::kExternalMemoryBytes).total()) / (1 << 20),
              595, 0.5);
  EXPECT_NE(part_fit_line(d).find("the tops' arrays and the records, W and Y kept on the board 212 of 1024 MiB of DDR3"),
            std::string::npos)
      << part_fit_line(d);
  BaResult over = d;
  over.device_bytes = Kc705Memory::kExternalMemoryBytes + 1;
  ASSERT_TRUE(model_fits_part(d)) << part_fit_line(d);
  EXPECT_FALSE(model_fits_part(over));
  EXPECT_NE(part_fit_line(over).find("MiB of DDR3-1600 x64 (over)"), std::string::npos) << part_fit_line(over);
}

TEST(PartFit, AStepOverTheBramBudgetMeansNoDesignFits) {
  BaResult r;
  r.s_engine_dsp = 3537;
  r.part_term_ii = 5;
  r.part_dsp = 713;
  r.hw_model = {{"s_tiles", 100, 0.5, 0, 0, 0, 1213, false}, {"y", 10, 0.05, 0, 0, 0, 12, false},
                {"total", 110, 0.55, 0, 0, 0, 1225, false}};
  r.bram18k_design = 1225;
  EXPECT_FALSE(model_fits_part(r));
  ASSERT_EQ(steps_over_bram(r).size(), 1u);
  EXPECT_EQ(steps_over_bram(r)[0], "s_tiles");
  const std::string line = part_fit_line(r);
  EXPECT_NE(line.find("over in s_tiles"), std::string::npos) << line;
  EXPECT_NE(line.find("NO variant fits"), std::string::npos) << line;
}

}  // namespace
}  // namespace lmhls::ba
