// The `seed` architecture's cycle model against the seed's Table 8 (KC705, 200 MHz), with the seed's own
// iteration counts: the acceptance band is +-25% of 4.768, 4.919 and 6.860 ms. Also the seed's
// DSP count (Table 5: 519) from its operator inventory (Table 10) and our FPU table.
#include <gtest/gtest.h>

#include "hls/rfm/rfm_cycle_model.hpp"

namespace {

struct SeedExperiment {
  int matches, case1, case2;
  double latency_ms;
};

TEST(SeedReproduction, Table8WithinTwentyFivePercent) {
  using Fpu = lmhls::Kintex7Fpu200<float>;
  const SeedExperiment experiments[] = {{20, 22, 12, 4.768}, {96, 20, 14, 4.919}, {573, 16, 14, 6.860}};
  for (const auto& ex : experiments) {
    const auto e = lmhls::rfm_seed_cycle_estimate<float, Fpu>(ex.matches, ex.case1, ex.case2);
    const double ms = double(e.total) / (Fpu::kClockMHz * 1e3);
    std::printf("EX n=%d: modeled %.3f ms, seed %.3f ms, ratio %.3f\n", ex.matches, ms, ex.latency_ms,
                ms / ex.latency_ms);
    EXPECT_GE(ms, 0.75 * ex.latency_ms) << ex.matches;
    EXPECT_LE(ms, 1.25 * ex.latency_ms) << ex.matches;
  }
}

TEST(SeedReproduction, DspOfTable10EqualsTable5) {
  EXPECT_EQ((lmhls::rfm_seed_cycle_estimate<float, lmhls::Kintex7Fpu200<float>>(96, 1, 0).dsp), 519);
}

}  // namespace
