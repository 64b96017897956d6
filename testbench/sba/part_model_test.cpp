// The part as data: a phase's DRAM term on a memory of several channels (each m_axi bundle on its own
// channel, every channel full when there are more bundles than channels), and the same shipped tops priced
// on the Alveo U55C's HBM beside the KC705's DDR3.
#include <gtest/gtest.h>

#include <string>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/sba_cycle_model.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/ba_settings.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/common/errors.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/part.hpp"

namespace lmhls {
namespace {

// Two channels of 10 GB/s: at 200 MHz 50 bytes per clock each at full efficiency, 25 at 0.5 (sequential),
// 12.5 at 0.25 (gathers), 32-byte DRAM bursts.
struct TwoChannelMemory : AlveoU55cMemory {
  static constexpr double kPeakBytesPerSecond = 20e9;
  static constexpr int kMemoryChannels = 2;
  static constexpr double kEfficiency = 0.5;
  static constexpr double kGatherEfficiency = 0.25;
  static constexpr int kDramBurstBytes = 32;
};

TEST(PartModel, ABundleMovesOneChannelsBytesAndEveryChannelFillsPastTheirCount) {
  sba::PhaseTraffic<TwoChannelMemory> one, two, three, gather;
  one.stream(2500);
  EXPECT_EQ(one.dram(200), 100) << "2500 B at 25 B per clock";
  two.stream(2500), two.stream(2500);
  EXPECT_EQ(two.dram(200), 100) << "two bundles on two channels take no longer than one";
  three.stream(2500), three.stream(2500), three.stream(2500);
  EXPECT_EQ(three.dram(200), 150) << "three bundles on two channels: 7500 B over both, 50 B per clock";
  gather.gather(10, 40);
  EXPECT_EQ(gather.dram(200), 52) << "10 gathers of two 32-byte bursts, 640 B at 12.5 B per clock: 51.2";
  // The KC705's one channel: the bundles' bytes add (0.7 x 12.8e9 / 200e6 = 44.8 B per clock).
  sba::PhaseTraffic<Kc705Memory> kc705;
  kc705.stream(4480), kc705.stream(4480);
  EXPECT_EQ(kc705.dram(200), 200);
}

TEST(PartModel, TheU55cFiguresAreTheDataSheetsLessTheShellsShare) {
  // 32 pseudo channels of 14.375 GB/s (UG1393); 9024 DSP48E2, 4032 BRAM18K, 960 URAM (DS978) less 10 %.
  EXPECT_DOUBLE_EQ(channel_bytes_per_second<AlveoU55cMemory>(), 14.375e9);
  EXPECT_EQ(AlveoU55cMemory::kDsp48Slices, 8121);
  EXPECT_EQ(AlveoU55cMemory::kBram18kBlocks, 3628);
  EXPECT_EQ(AlveoU55cMemory::kUramBlocks, 864);
  EXPECT_NEAR(AlveoU55cMemory::kHostLinkBytesPerSecond, 15.754e9, 0.001e9) << "Gen3 x16, 128b/130b";
  EXPECT_DOUBLE_EQ(channel_bytes_per_second<Kc705Memory>(), Kc705Memory::kPeakBytesPerSecond);
}

TEST(PartModel, APartIsNamedOrRefusedInOneLine) {
  EXPECT_EQ(device::parse_part("kc705"), device::Part::kKc705);
  EXPECT_EQ(device::parse_part("u55c"), device::Part::kU55c);
  try {
    device::parse_part("u280\x1b[2J");
    FAIL() << "accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    const std::string what = e.what();
    EXPECT_NE(what.find("--part: expected kc705 or u55c, got 'u280"), std::string::npos) << what;
    EXPECT_EQ(what.find('\x1b'), std::string::npos) << "the value is quoted printable";
  }
  ba::BaSettings s;
  s.part = "u55c";
  const ba::BaOptions o = ba::to_options(s);
  EXPECT_EQ(o.device.part, device::Part::kU55c);
  EXPECT_EQ(o.device.board_memory_bytes, 16L << 30) << "the records, W and Y are kept in the part's memory";
}

// On the U55C the buffers kept on the board must also fit the pseudo-channel ranges the link gives them:
// both record buffers in HBM[0:7] (4 GiB, 512 B per observation in double: 2 x 4 words of 64 B), W and Y
// in 2 GiB each (256 B): 8388608 observations at most, where the 16 GiB alone would hold twice as many.
TEST(PartModel, TheBuffersKeptOnTheU55cMustFitTheirRanges) {
  const device::ResidentRanges r = device::resident_ranges(device::part_spec(device::Part::kU55c));
  const long budget = AlveoU55cMemory::kExternalMemoryBytes, most = 8388608;
  EXPECT_TRUE(device::sba_design_memory(false, device::Part::kU55c, most, budget, r).resident);
  EXPECT_FALSE(device::sba_design_memory(false, device::Part::kU55c, most + 1, budget, r).resident);
  EXPECT_TRUE(device::sba_design_memory(false, device::Part::kU55c, most + 1, budget).resident) << "the budget alone would keep them";
  EXPECT_TRUE(device::sba_design_memory(true, device::Part::kU55c, 2 * most, budget, r).resident) << "float: half the bytes";
  // The KC705's one bank: its ranges are the whole memory, so only the total decides (832940, the limit
  // docs/deploy.md gives).
  const device::ResidentRanges k = device::resident_ranges(device::part_spec(device::Part::kKc705));
  EXPECT_TRUE(device::sba_design_memory(false, device::Part::kKc705, 832940, Kc705Memory::kExternalMemoryBytes, k).resident);
  EXPECT_FALSE(device::sba_design_memory(false, device::Part::kKc705, 832941, Kc705Memory::kExternalMemoryBytes, k).resident);
}

ba::BaResult one_step(device::Part part, device::Backend backend) {
  ba::SyntheticOptions so;
  so.cameras = 20;
  so.points = 400;
  ba::BaOptions opt;
  opt.max_iterations = 1;
  opt.device.part = part;
  opt.device.backend = backend;
  opt.device.board_memory_bytes = device::part_spec(part).external_bytes;
  return ba::bundle_adjust(ba::make_synthetic(so).initial, opt);
}

// Each step at its fastest has the same schedule (compute terms) on both parts, only the memory terms and
// the budgets are the part's. Every bundle has a channel of its own on the U55C, 14.375 GB/s at 0.85 where
// the KC705's one channel gives every bundle together 12.8 GB/s at 0.7, so no step's DRAM term rises. The
// shipped design is each part's own: on the U55C its S-tile engine and linearisation.
TEST(PartModel, TheStepsArePricedOnEachPartsMemoryAndTheDesignIsThePartsOwn) {
  const ba::BaResult k = one_step(device::Part::kKc705, device::Backend::kTemplate),
                     u = one_step(device::Part::kU55c, device::Backend::kTemplate);
  ASSERT_EQ(k.hw_model.size(), u.hw_model.size());
  for (std::size_t s = 0; s < k.hw_model.size(); ++s) {
    SCOPED_TRACE(k.hw_model[s].step);
    EXPECT_EQ(k.hw_model[s].compute_cycles, u.hw_model[s].compute_cycles);
    EXPECT_LE(u.hw_model[s].dram_cycles, k.hw_model[s].dram_cycles);
    EXPECT_LE(u.hw_model[s].cycles, k.hw_model[s].cycles);
    EXPECT_EQ(k.hw_model[s].bram18k, u.hw_model[s].bram18k);
  }
  EXPECT_LT(u.hw_model.back().cycles, k.hw_model.back().cycles);
  EXPECT_LT(u.part_total_cycles, k.part_total_cycles);
  EXPECT_EQ(k.part_term_ii, device::s_tile_top_for(false, device::Part::kKc705).term_ii);
  EXPECT_EQ(u.part_term_ii, device::s_tile_top_for(false, device::Part::kU55c).term_ii);
  EXPECT_LT(u.part_term_ii, k.part_term_ii) << "the U55C's DSP48 hold a faster engine";
  EXPECT_EQ(u.part_jacobian_ii, device::jacobian_top_for(false, device::Part::kU55c).term_ii);
  EXPECT_GT(ba::design_dsp(u), ba::design_dsp(k));
  EXPECT_LE(ba::design_dsp(u), 8121);
  const nlohmann::json fk = ba::hw_model_json(k)["fit"], fu = ba::hw_model_json(u)["fit"];
  EXPECT_EQ(fk["part"], "xc7k325tffg900-2");
  EXPECT_EQ(fu["part"], "xcu55c-fsvh2892-2L-e");
  EXPECT_EQ(fu["dsp_budget"], 8121);
  EXPECT_EQ(fu["bram18k_budget"], 3628);
  EXPECT_EQ(fu["uram_budget"], 864);
  EXPECT_EQ(fu["ddr_budget_bytes"], 16L << 30);
  EXPECT_TRUE(fu["fits"]);
  EXPECT_NE(ba::part_fit_line(u).find("of 16384 MiB of HBM2"), std::string::npos) << ba::part_fit_line(u);
  EXPECT_EQ(ba::hw_model_json(u)["memory"]["channels"], 32);
}

// Through the shipped tops the bytes a step moves are the part's design's, and their time is the part's
// link's: PCIe Gen3 x16 against the KC705's Gen2 x8.
TEST(PartModel, TheLinkIsThePartsAndTheBytesTheTops) {
  const ba::BaResult k = one_step(device::Part::kKc705, device::Backend::kCsim),
                     u = one_step(device::Part::kU55c, device::Backend::kCsim);
  // The U55C's S-tile top sums a tile on 2 rotating lanes where the KC705's (TermII 13 against 4) uses 1: the
  // tiles, and the step, agree to rounding (a sum of n terms reordered: within n u of its magnitude).
  EXPECT_NEAR(k.final_cost, u.final_cost, 1e-12 * k.final_cost) << "the part changes the summation order only";
  ASSERT_GT(k.s_tile_use.to_device_bytes, 0);
  EXPECT_EQ(k.s_tile_use.to_device_bytes, u.s_tile_use.to_device_bytes);
  EXPECT_EQ(k.s_tile_use.from_device_bytes, u.s_tile_use.from_device_bytes);
  EXPECT_NEAR(u.s_tile_use.transfer_ms / k.s_tile_use.transfer_ms,
              Kc705Memory::kHostLinkBytesPerSecond / AlveoU55cMemory::kHostLinkBytesPerSecond, 1e-12);
  EXPECT_EQ(u.s_tile_use.call_overhead_ms, k.s_tile_use.call_overhead_ms);
  const nlohmann::json link = ba::hw_model_json(u)["link"];
  EXPECT_NE(link["link"].get<std::string>().find("Alveo U55C's PCIe Gen3 x16"), std::string::npos) << link.dump();
}

}  // namespace
}  // namespace lmhls
