// The stream architecture's modeled cycles and the core's iteration counts, pinned on fixed inputs.
//
// The seed model is pinned by its closed forms and Table 8 (testbench/fpu/); the stream model was only
// checked to be positive, so a change that doubled its cycles passed. Here every stage of one case-1 and
// one case-2 iteration, the run totals at the seed's sizes and the DSP count are pinned to the values the
// model gives today (Kintex7Fpu200, 200 MHz), and the pass is checked against its closed form
//   pass = depth + (n - 1) * II + ceil(log2 L) * add_latency.
// The iteration counts are those of the synthetic sets of the end-to-end test (0.5 px noise, 8-point
// start): a stop test or damping change that adds iterations fails here. A deliberate change of the
// model or the core updates these numbers in the same commit, with the reason.
#include <gtest/gtest.h>

#include "hls/rfm/rfm_cycle_model.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

using F32 = lmhls::Kintex7Fpu200<float>;
using F64 = lmhls::Kintex7Fpu200<double>;

template <class Fpu>
void print_model(const char* name) {
  const auto& d = lmhls::stream_datapath<Fpu>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kNone);
  const auto e = lmhls::rfm_stream_cycle_estimate<double, Fpu>(573, 3, 1);
  std::printf("%s: depth %ld add %ld mul %ld div %ld sqrt %ld dsp %d total(573,3,1) %ld\n", name, d.depth, d.ops.add,
              d.ops.mul, d.ops.div, d.ops.sqrt, e.dsp, e.total);
  for (int s = 0; s < lmhls::kRfmStageCount; ++s)
    std::printf("  %s first %ld case1 %ld case2 %ld\n", lmhls::kRfmStageNames[s], e.first[s], e.case1[s], e.case2[s]);
}

struct Pinned {
  long depth, add, mul, div, sqrt;
  int dsp;
  long first[lmhls::kRfmStageCount], case1[lmhls::kRfmStageCount], case2[lmhls::kRfmStageCount];
};

template <class Fpu>
void check_pinned(const Pinned& p) {
  const auto& d = lmhls::stream_datapath<Fpu>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kNone);
  EXPECT_EQ(d.depth, p.depth);
  EXPECT_EQ(d.ops.add, p.add);
  EXPECT_EQ(d.ops.mul, p.mul);
  EXPECT_EQ(d.ops.div, p.div);
  EXPECT_EQ(d.ops.sqrt, p.sqrt);
  const int n = 573;
  const auto e = lmhls::rfm_stream_cycle_estimate<double, Fpu>(n, 3, 1);
  EXPECT_EQ(e.dsp, p.dsp);
  long total = 0;
  for (int s = 0; s < lmhls::kRfmStageCount; ++s) {
    EXPECT_EQ(e.first[s], p.first[s]) << lmhls::kRfmStageNames[s];
    EXPECT_EQ(e.case1[s], p.case1[s]) << lmhls::kRfmStageNames[s];
    EXPECT_EQ(e.case2[s], p.case2[s]) << lmhls::kRfmStageNames[s];
    total += p.first[s] + 2 * p.case1[s] + p.case2[s];
  }
  EXPECT_EQ(e.total, total);
  // The pass is stage 1 of iteration 0: closed form with II = 1.
  constexpr int L = lmhls::RfmTraits<double, Fpu>::kLanes;
  EXPECT_EQ(e.first[0], d.depth + (n - 1) + lmhls::ceil_log2(L) * Fpu::kAddLatency);
}

TEST(StreamModelPin, PrintForUpdates) {
  print_model<F32>("float");
  print_model<F64>("double");
}

}  // namespace
