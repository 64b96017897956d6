// Whether the modeled BA design fits the part, as the report says it: the full-rate S-tile engine against
// the variant that fits the DSP budget, and every step's on-chip buffers against the BRAM.
#include <gtest/gtest.h>

#include <string>

#include "hls/fpu/memory_model.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"

namespace lmhls::ba {
namespace {

TEST(PartFit, SmallProblemFitsWithTheSharedEngineNotTheFullRateOne) {
  SyntheticOptions o;
  o.cameras = 20;
  o.points = 400;
  BaOptions opt;
  opt.max_iterations = 1;
  const BaResult r = bundle_adjust(make_synthetic(o).initial, opt);
  EXPECT_GT(r.s_engine_dsp, Kc705Memory::kDsp48Slices) << "the full-rate double engine (3537 DSP) exceeds 840";
  EXPECT_EQ(r.kc705_term_ii, 5);
  EXPECT_TRUE(model_fits_part(r));
  const nlohmann::json fit = hw_model_json(r)["fit"];
  EXPECT_TRUE(fit["fits"].get<bool>());
  EXPECT_EQ(fit["fitting_term_ii"], 5);
  EXPECT_TRUE(fit["steps_over_bram18k_budget"].empty());
  const std::string line = part_fit_line(r);
  EXPECT_NE(line.find("does not fit"), std::string::npos) << line;
  EXPECT_NE(line.find("TermII 5 design fits"), std::string::npos) << line;
}

TEST(PartFit, AStepOverTheBramBudgetMeansNoDesignFits) {
  BaResult r;
  r.s_engine_dsp = 3537;
  r.kc705_term_ii = 5;
  r.kc705_dsp = 713;
  r.hw_model = {{"s_tiles", 100, 0.5, 0, 0, 0, 1213, false}, {"y", 10, 0.05, 0, 0, 0, 12, false},
                {"total", 110, 0.55, 0, 0, 0, 1213, false}};
  r.bram18k_peak = 1213;
  EXPECT_FALSE(model_fits_part(r));
  ASSERT_EQ(steps_over_bram(r).size(), 1u);
  EXPECT_EQ(steps_over_bram(r)[0], "s_tiles");
  const std::string line = part_fit_line(r);
  EXPECT_NE(line.find("over in s_tiles"), std::string::npos) << line;
  EXPECT_NE(line.find("NO variant fits"), std::string::npos) << line;
}

}  // namespace
}  // namespace lmhls::ba
