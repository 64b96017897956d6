// The fixed-latency FPU model: closed-form loop cycles, accumulators at L-1 / L / L+1 lanes, and a
// table change that must move both the structure (lanes, tree depth) and the estimate consistently.
#include <gtest/gtest.h>

#include "hls/fpu/cycle_model.hpp"
#include "hls/fpu/timed_scalar.hpp"
#include "hls/rfm/rfm_cycle_model.hpp"

namespace {

using F32 = lmhls::Kintex7Fpu200<float>;

// A user-supplied part: same members, slower adder.
struct SlowAdderPart {
  static constexpr double kClockMHz = 300.0;
  static constexpr int kAddLatency = 8, kMulLatency = 4, kDivLatency = 20, kSqrtLatency = 20, kCmpLatency = 1;
  static constexpr int kAddDsp = 2, kMulDsp = 3, kDivDsp = 0, kSqrtDsp = 0, kCmpDsp = 0;
};

TEST(CycleModel, PipelinedLoopClosedForm) {
  EXPECT_EQ(lmhls::pipelined_loop_cycles(10, 1, 1), 10);
  EXPECT_EQ(lmhls::pipelined_loop_cycles(10, 1, 100), 109);
  EXPECT_EQ(lmhls::pipelined_loop_cycles(273, 7, 20), 273 + 7 * 19);
  EXPECT_EQ(lmhls::pipelined_loop_cycles(5, 2, 0), 0);
}

TEST(CycleModel, AccumulatorLanesAroundAdderLatency) {
  constexpr int L = F32::kAddLatency;
  static_assert(lmhls::FpuStructure<F32>::kAccumulatorLanes == L, "lanes follow the adder latency");
  // Fewer lanes than the latency: a lane is busy for L cycles, so the loop slows to ceil(L / lanes).
  EXPECT_EQ(lmhls::accumulator_ii<F32>(L - 1), (L + L - 2) / (L - 1));
  EXPECT_EQ(lmhls::accumulator_ii<F32>(L), 1);
  EXPECT_EQ(lmhls::accumulator_ii<F32>(L + 1), 1);
  const long n = 573;
  const auto tree = [](int lanes) { return lmhls::ceil_log2(lanes) * F32::kAddLatency; };
  // strided_dot's static lanes by blocks: ceil(n / lanes) trips of `lanes` products, one trip every lanes x
  // accumulator_ii clocks, its last product entering lanes - 1 clocks after its first, then the tree.
  const auto blocks = [&](int lanes) { return (n + lanes - 1) / lanes; };
  EXPECT_EQ(lmhls::inner_product_cycles<F32>(n, L - 1),
            F32::kMulLatency + F32::kAddLatency + (L - 2) +
                (L - 1) * lmhls::accumulator_ii<F32>(L - 1) * (blocks(L - 1) - 1) + tree(L - 1));
  static_assert(L == 4, "the counts below are for an adder of latency 4");
  // At lanes >= the latency: one product a clock, plus the padding of the last trip (573 = 4 x 143 + 1:
  // three clocks; = 5 x 114 + 3: two).
  EXPECT_EQ(lmhls::inner_product_cycles<F32>(n, L), (n - 1) + 3 + F32::kMulLatency + F32::kAddLatency + tree(L));
  EXPECT_EQ(lmhls::inner_product_cycles<F32>(n, L + 1),
            (n - 1) + 2 + F32::kMulLatency + F32::kAddLatency + tree(L + 1));
  // More lanes than needed buy nothing but a deeper tree.
  EXPECT_GT(lmhls::inner_product_cycles<F32>(n, L - 1), lmhls::inner_product_cycles<F32>(n, L));
  EXPECT_GE(lmhls::inner_product_cycles<F32>(n, L + 1), lmhls::inner_product_cycles<F32>(n, L));
}

TEST(CycleModel, TimedScalarMeasuresCriticalPath) {
  using X = lmhls::Timed<F32>;
  const X a(1.0), b(2.0), c(3.0);
  const X d = a * b + c;  // mul then add
  EXPECT_EQ(d.t, F32::kMulLatency + F32::kAddLatency);
  EXPECT_DOUBLE_EQ(d.v, 5.0);
  const X e = lmhls::hls_sqrt(d) / a;
  EXPECT_EQ(e.t, d.t + F32::kSqrtLatency + F32::kDivLatency);
}

TEST(CycleModel, ChangingTheTableMovesStructureAndEstimate) {
  static_assert(lmhls::FpuStructure<SlowAdderPart>::kAccumulatorLanes == 8, "lanes follow the table");
  EXPECT_EQ(lmhls::FpuStructure<SlowAdderPart>::reduction_depth(8), 3 * 8);
  EXPECT_EQ(lmhls::FpuStructure<F32>::reduction_depth(4), 2 * 4);
  // The stream datapath gets deeper by exactly the extra adder latency along its critical path, and
  // the run estimate grows accordingly.
  const auto fast = lmhls::rfm_stream_cycle_estimate<float, F32>(573, 6, 6);
  const auto slow = lmhls::rfm_stream_cycle_estimate<float, SlowAdderPart>(573, 6, 6);
  EXPECT_GT(slow.total, fast.total);
  const auto& df = lmhls::stream_datapath<F32>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kNone);
  const auto& ds = lmhls::stream_datapath<SlowAdderPart>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kNone);
  EXPECT_EQ(df.ops.add, ds.ops.add);  // same code, same operators
  EXPECT_GT(ds.depth, df.depth);
  // Pass cycles grow only by the depth and tree difference: II stays 1 because lanes = latency.
  const long pass_fast = lmhls::pipelined_loop_cycles(df.depth, 1, 573) + lmhls::FpuStructure<F32>::reduction_depth(4);
  const long pass_slow =
      lmhls::pipelined_loop_cycles(ds.depth, 1, 573) + lmhls::FpuStructure<SlowAdderPart>::reduction_depth(8);
  EXPECT_EQ(pass_slow - pass_fast, (ds.depth - df.depth) + (24 - 8));
  // The seed model's inner products follow the adder too.
  EXPECT_GT((lmhls::rfm_seed_cycle_estimate<float, SlowAdderPart>(96, 20, 14).case1[4]),
            (lmhls::rfm_seed_cycle_estimate<float, F32>(96, 20, 14).case1[4]));
}

TEST(CycleModel, RunSumsCaseFlows) {
  const auto e = lmhls::rfm_seed_cycle_estimate<float, F32>(96, 20, 14);
  long total = 0;
  for (int s = 0; s < lmhls::kRfmStageCount; ++s) {
    EXPECT_EQ(e.per_stage[s], e.first[s] + 19 * e.case1[s] + 14 * e.case2[s]);
    total += e.per_stage[s];
  }
  EXPECT_EQ(e.total, total + e.load.cycles());  // plus the one-off load of the matches (memory model)
  EXPECT_EQ(e.case2[3], 0);  // case 2 computes no Jacobian
  EXPECT_EQ(e.case2[4], 0);
}

}  // namespace
