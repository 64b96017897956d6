// The RFM LM core through the device layer: every shipped RFM top called in C-simulation with the buffers
// its ports take, against the template path on the same matches; the top's limits; the transfer model.
//
// Tolerance of csim vs template. Both run the same kernel template on the same normalised scalars; they
// differ only in the instance (the top's MaxMatches against the host's, which sizes arrays but not the
// arithmetic) and in compilation (the host's stream kernel is also cloned for AVX2, without FMA). Neither
// changes the order of any sum, so the results are expected bit for bit; the test allows 16 units of
// roundoff u of the scalar per entry of the unit-norm F and on the costs, so that a compiler that rounds
// one product differently (x87 excess precision, a contraction) reports a difference of rounding, not a
// failure, while a wrong port, a swapped argument or a lost setting changes F far above it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "hls/rfm/rfm_match_buffer.hpp"
#include "host/common/errors.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/rfm_top.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace lmhls::device {
namespace {

RefineOptions options_of(const RfmTop& top, Backend backend) {
  RefineOptions o;
  o.arch = top.arch;
  o.precision = top.single_precision ? Precision::kFloat : Precision::kDouble;
  o.device.backend = backend;
  return o;
}

TwoView scene(int n, std::uint64_t seed) {
  TwoViewSpec spec;
  spec.matches = n;
  spec.noise_px = 0.7;
  spec.seed = seed;
  spec.outlier_fraction = 0.05;
  return make_two_view(spec);
}

TEST(DeviceRfm, EveryShippedTopInCsimEqualsTheTemplate) {
  ASSERT_EQ(shipped_rfm_tops().size(), 4u) << "hls/tops/shipped_tops.txt lists four RFM tops";
  for (const RfmTop& top : shipped_rfm_tops()) {
    const double u = top.single_precision ? std::numeric_limits<float>::epsilon() / 2
                                          : std::numeric_limits<double>::epsilon() / 2;
    // Small and full: 40 matches, and the top's maximum (its last word full).
    for (const int n : {40, top.max_matches}) {
      const TwoView v = scene(n, 7 + static_cast<std::uint64_t>(n));
      for (const RobustLoss loss : {RobustLoss::kNone, RobustLoss::kCauchy}) {
        RefineOptions t = options_of(top, Backend::kTemplate), c = options_of(top, Backend::kCsim);
        t.loss = c.loss = loss;
        const Eigen::Matrix3d F0 = eight_point_fundamental(v.noisy);
        const RefineResult a = refine_fundamental(v.noisy, F0, t);
        const RefineResult b = refine_fundamental(v.noisy, F0, c);
        SCOPED_TRACE(std::string(top.name) + ", n " + std::to_string(n) + ", loss " + std::to_string(int(loss)));
        EXPECT_EQ(a.status, b.status);
        EXPECT_EQ(a.iterations, b.iterations);
        EXPECT_EQ(a.case1, b.case1);
        EXPECT_EQ(a.case2, b.case2);
        EXPECT_LE((a.F - b.F).cwiseAbs().maxCoeff(), 16 * u);
        EXPECT_LE(std::abs(a.objective_final - b.objective_final), 16 * u * a.objective_final);
        EXPECT_EQ(b.hw_model.backend, "csim");
        EXPECT_EQ(b.hw_model.top, top.name);
        EXPECT_EQ(a.hw_model.top, top.name) << "the template's figures are those of the same top";
        EXPECT_LE(b.hw_model.cycles, a.hw_model.cycles);
  EXPECT_LT(a.hw_model.cycles - b.hw_model.cycles, 100) << "301 matches: a few hundred load clocks at most";
        // And the refinement did something: the objective fell.
        EXPECT_LT(b.objective_final, b.objective_initial);
      }
    }
  }
}

// The top the refinement calls is one of the part's design (the list's parts column), for every part.
TEST(DeviceRfm, TheTopCalledIsOfThePartsDesign) {
  for (const Part part : {Part::kKc705, Part::kU55c})
    for (const RfmArch arch : {RfmArch::kSeed, RfmArch::kStream})
      for (const bool single : {false, true}) {
        const RfmTop& top = rfm_top_for(arch, single, part);
        EXPECT_EQ(top.arch, arch);
        EXPECT_EQ(top.single_precision, single);
        EXPECT_NE(shipped_top_parts(top.name).find(part_spec(part).name), std::string::npos)
            << top.name << " is not of the " << part_spec(part).name << "'s design";
        EXPECT_EQ(rfm_top_holding(arch, single, part, top.max_matches + 1), nullptr);
      }
}

TEST(DeviceRfm, MoreMatchesThanTheTopHoldsAreRefusedNamingIt) {
  const RfmTop& top = rfm_top_for(RfmArch::kStream, false, Part::kKc705);
  const TwoView v = scene(top.max_matches + 1, 3);
  const Eigen::Matrix3d F0 = eight_point_fundamental(v.noisy);
  try {
    refine_fundamental(v.noisy, F0, options_of(top, Backend::kCsim));
    FAIL() << "csim accepted more matches than its top holds";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDeviceUnavailable);
    const std::string what = e.what();
    EXPECT_NE(what.find(top.name), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(top.max_matches)), std::string::npos) << what;
  }
  // The template still refines them, and says no shipped top holds them.
  const RefineResult r = refine_fundamental(v.noisy, F0, options_of(top, Backend::kTemplate));
  EXPECT_TRUE(r.hw_model.top.empty());
  EXPECT_EQ(r.hw_model.end_to_end_ms, 0);
  EXPECT_TRUE(to_json(r)["hw_model"]["top"].is_null());
}

// The transfer model against the ports, counted here by hand: the match words a top reads (K matches of
// 4 scalars per 64-byte word), F_init in; F_out, 3 counters, 3 costs out. Over the KC705's PCIe Gen2 x8 at
// 4 GB/s and efficiency 0.75 (hls/fpu/memory_model.hpp).
TEST(DeviceRfm, TransferBytesAreThoseOfThePorts) {
  for (const RfmTop& top : shipped_rfm_tops()) {
    const int scalar = top.single_precision ? 4 : 8, per_word = 64 / (4 * scalar), n = 301;
    const long words = (n + per_word - 1) / per_word;
    const TwoView v = scene(n, 11);
    const RefineResult r = refine_fundamental(v.noisy, eight_point_fundamental(v.noisy), options_of(top, Backend::kCsim));
    SCOPED_TRACE(top.name);
    EXPECT_EQ(r.hw_model.to_device_bytes, words * 64 + 9 * scalar);
    EXPECT_EQ(r.hw_model.from_device_bytes, 9 * scalar + 3 * 4 + 3 * scalar);
    const double link_ms = 1e3 * double(r.hw_model.to_device_bytes + r.hw_model.from_device_bytes) / (4e9 * 0.75);
    EXPECT_NEAR(r.hw_model.transfer_ms, link_ms, 1e-12);
    EXPECT_NEAR(r.hw_model.end_to_end_ms, r.hw_model.latency_ms + link_ms + 0.025, 1e-12);
  }
}

// The same call priced on the U55C (--part u55c): the same bytes, over its PCIe Gen3 x16 (128b/130b, 15.75
// GB/s at the same 0.75); within a few clocks the same cycles: only the load of the matches (one stream of a
// few KiB, at the KC705's DDR3 rate DRAM-bound) is faster, every LM iteration runs on chip; and its part and
// DSP budget in the report.
TEST(DeviceRfm, OnTheU55cTheSameBytesCrossItsLink) {
  const RfmTop& top = shipped_rfm_tops().front();
  const TwoView v = scene(301, 11);
  RefineOptions kc705 = options_of(top, Backend::kCsim), u55c = kc705;
  u55c.device.part = Part::kU55c;
  const RefineResult a = refine_fundamental(v.noisy, eight_point_fundamental(v.noisy), kc705),
                     b = refine_fundamental(v.noisy, eight_point_fundamental(v.noisy), u55c);
  EXPECT_EQ(a.hw_model.to_device_bytes, b.hw_model.to_device_bytes);
  EXPECT_LE(b.hw_model.cycles, a.hw_model.cycles);
  EXPECT_LT(a.hw_model.cycles - b.hw_model.cycles, 100) << "301 matches: a few hundred load clocks at most";
  const double link_ms =
      1e3 * double(b.hw_model.to_device_bytes + b.hw_model.from_device_bytes) / (8e9 * 16 * 128 / 130 / 8 * 0.75);
  EXPECT_NEAR(b.hw_model.transfer_ms, link_ms, 1e-12);
  EXPECT_EQ(to_json(b)["hw_model"]["part"], "xcu55c-fsvh2892-2L-e");
  EXPECT_EQ(to_json(a)["hw_model"]["part"], "xc7k325tffg900-2");
  EXPECT_EQ(b.hw_model.part_dsp, 8121);
}

TEST(DeviceRfm, PackedWordsHoldTheRowsInOrderAndZeroPadding) {
  const double rows[5][4] = {{1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {13, 14, 15, 16}, {17, 18, 19, 20}};
  RfmMatchWord<float> f[3];
  pack_match_words<float>(rows, 5, f, 3);  // 4 matches per float word: 2 words used, the third all zero
  for (int i = 0; i < 12; ++i)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(f[i / 4].m[i % 4][c], i < 5 ? float(rows[i][c]) : 0.0f) << i << " " << c;
  RfmMatchWord<double> d[3];
  pack_match_words<double>(rows, 5, d, 3);  // 2 per double word: the third word holds row 4 and a zero row
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(d[i / 2].m[i % 2][c], i < 5 ? rows[i][c] : 0.0) << i << " " << c;
}

}  // namespace
}  // namespace lmhls::device
