// The stream architecture's modeled cycles and the core's iteration counts, pinned on fixed inputs.
//
// The seed model is pinned by its closed forms and Table 8 (testbench/fpu/); the stream model was only
// checked to be positive, so a change that doubled its cycles passed. Here every stage of one case-1 and
// one case-2 iteration, the run totals at the seed's sizes and the DSP count are pinned to the values the
// model gives today (Kintex7Fpu200, 200 MHz), and the pass and the LDL^T solve are checked against closed
// forms of their loops as written (rfm_objective_stream.hpp, ldlt_solve.hpp):
//   pass = depth + (ceil(n / L) L - 1)                 the fused loop, II = 1, padded to whole lane blocks
//        + (tree + 1) + (kStreamSums - 1)              the 36 lane sets through one adder tree, II = 1
//        + kStreamUpper + 2 P                          unpacking A (one clock per entry, two per row)
//        [+ cauchy depth + (ceil(n / L) L - 1) + tree]  the Cauchy loss's cost pass and its fold.
// The iteration counts are those of the synthetic sets of the end-to-end test (0.5 px noise, 8-point
// start): a stop test or damping change that adds iterations fails here. A deliberate change of the
// model or the core updates these numbers in the same commit, with the reason.
#include <gtest/gtest.h>

#include "hls/rfm/rfm_cycle_model.hpp"
#include "host/device/rfm_top.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

using F32 = lmhls::Kintex7Fpu200<float>;
using F64 = lmhls::Kintex7Fpu200<double>;

template <class T, class Fpu>
void print_model(const char* name) {
  const auto& d = lmhls::stream_datapath<Fpu>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kNone);
  const auto e = lmhls::rfm_stream_cycle_estimate<T, Fpu>(573, 3, 1);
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

template <class T, class Fpu>
void check_pinned(const Pinned& p) {
  const auto& d = lmhls::stream_datapath<Fpu>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kNone);
  EXPECT_EQ(d.depth, p.depth);
  EXPECT_EQ(d.ops.add, p.add);
  EXPECT_EQ(d.ops.mul, p.mul);
  EXPECT_EQ(d.ops.div, p.div);
  EXPECT_EQ(d.ops.sqrt, p.sqrt);
  const int n = 573;
  const auto e = lmhls::rfm_stream_cycle_estimate<T, Fpu>(n, 3, 1);
  EXPECT_EQ(e.dsp, p.dsp);
  long total = 0;
  for (int s = 0; s < lmhls::kRfmStageCount; ++s) {
    EXPECT_EQ(e.first[s], p.first[s]) << lmhls::kRfmStageNames[s];
    EXPECT_EQ(e.case1[s], p.case1[s]) << lmhls::kRfmStageNames[s];
    EXPECT_EQ(e.case2[s], p.case2[s]) << lmhls::kRfmStageNames[s];
    total += p.first[s] + 2 * p.case1[s] + p.case2[s];
  }
  // The load: 573 x 16 (float) or 32 (double) bytes over the 512-bit bundle and the KC705's DDR3 at 70%
  // of 12.8 GB/s: DRAM-bound, ceil(bytes * 200e6 / 8.96e9) = 205 (float) / 410 (double) clocks.
  const long bytes = 573L * 4 * long(sizeof(T));
  EXPECT_EQ(e.load.port_cycles, (bytes * 8 + 511) / 512);
  EXPECT_EQ(e.load.dram_cycles, sizeof(T) == 4 ? 205 : 410);
  EXPECT_TRUE(e.load.bandwidth_bound());
  EXPECT_EQ(e.total, total + e.load.cycles());
  // On chip (1024-match tops): four coordinate arrays in kMatchesPerWord banks and the residual buffer
  // (float: 4 x 4 x 1 + 2 = 18, double: 4 x 2 x 2 + 4 = 20 BRAM18K), plus the gmem port's read buffer,
  // 16 requests x 16 beats of 512 bits = 15 blocks of 512 x 36.
  EXPECT_EQ(e.bram18k, (sizeof(T) == 4 ? 18 : 20) + 15);
  // The pass is stage 1 of iteration 0: closed form of its loops (header comment).
  constexpr int L = lmhls::RfmTraits<T, Fpu>::kPassLanes;
  const long padded = (n + L - 1) / L * L, tree = lmhls::ceil_log2(L) * Fpu::kAddLatency;
  const long unpack = lmhls::kStreamUpper + 2 * lmhls::kStreamParams;
  EXPECT_EQ(e.first[0], d.depth + (padded - 1) + (tree + 1) + (lmhls::kStreamSums - 1) + unpack);
  const auto& dc = lmhls::stream_datapath<Fpu>(lmhls::RfmResidual::kSymmetric, lmhls::RobustLoss::kCauchy);
  const auto& cauchy = lmhls::stream_measured<Fpu>().cauchy_cost;
  const auto ec = lmhls::rfm_stream_cycle_estimate<T, Fpu>(n, 3, 1, lmhls::RfmResidual::kSymmetric,
                                                           lmhls::RobustLoss::kCauchy);
  EXPECT_EQ(ec.first[0], dc.depth + (padded - 1) + (tree + 1) + (lmhls::kStreamSums - 1) + unpack +
                             cauchy.depth + (padded - 1) + tree);
  // The cost pass as written: f * f, c * c, s / c^2, 1 + u, log, c^2 * log, the lane add.
  EXPECT_EQ(cauchy.ops.mul, 3);
  EXPECT_EQ(cauchy.ops.add, 2);
  EXPECT_EQ(cauchy.ops.div, 2);  // the divide and the logarithm (timed_scalar.hpp prices it as one)
  // The top holds the cost pass whatever loss a run selects: the same DSP with and without it.
  EXPECT_EQ(ec.dsp, e.dsp + int(lmhls::dsp_of<Fpu>(dc.ops) - lmhls::dsp_of<Fpu>(d.ops)));
}

// ldlt_cycles against a hand count of ldlt_solve's loops for P = 7 in float (add 4, mul 3, divide 16):
// column j: pivot chain 4j + 2*3, + divide 16 + 1 control = 4j + 23; its 6 - j rows one after another,
// each chain + multiply + 1 = 4j + 10: columns 83 + 97 + 103 + 101 + 91 + 73 + 47 = 595; forward
// sum_i (4i + 3 + 1) = 112; backward sum_i (4(6 - i) + 2*3 + 1) = 133; plus A + mu I (4): 844.
TEST(StreamModelPin, LdltCyclesCountTheLoopsAsWritten) {
  EXPECT_EQ(lmhls::ldlt_cycles<F32>(7), 844);
}

TEST(StreamModelPin, PrintForUpdates) {
  print_model<float, F32>("float");
  print_model<double, F64>("double");
}

// Kintex7Fpu200, 573 matches, symmetric residual, no loss, a run of 3 case-1 and 1 case-2 iterations.
// Stage order: 1_evaluate 2_gain_ratio 3_accept 4_jacobian 5_normal_equations 6_damping 7_solve 8_stop.
TEST(StreamModelPin, FloatStagesTotalsAndDsp) {
  const Pinned p{119, 95, 206, 4, 1, 840,
                 {784, 0, 0, 0, 0, 6, 844, 36},
                 {817, 35, 1, 0, 0, 21, 844, 36},
                 {817, 35, 0, 0, 0, 21, 844, 36}};
  check_pinned<float, F32>(p);
  EXPECT_EQ((lmhls::rfm_stream_cycle_estimate<float, F32>(573, 3, 1).total), 6931 + 205);
}

TEST(StreamModelPin, DoubleStagesTotalsAndDsp) {
  const Pinned p{211, 95, 206, 4, 1, 2625,
                 {879, 0, 0, 0, 0, 9, 1342, 60},
                 {938, 57, 1, 0, 0, 35, 1342, 60},
                 {938, 57, 0, 0, 0, 35, 1342, 60}};
  check_pinned<double, F64>(p);
  EXPECT_EQ((lmhls::rfm_stream_cycle_estimate<double, F64>(573, 3, 1).total), 9588 + 410);
}

// At II = k the fused loop over the padded matches takes (k - 1) (padded - 1) clocks more per pass (one
// pass per evaluation: the first iteration's and every later one's), and the datapath's operators are
// shared k ways: its DSP48 fall to ceil(pass / k) + ceil(cauchy / k) + the shared control.
TEST(StreamModelPin, MatchIiStretchesTheLoopsOverMatchesAndSharesTheirOperators) {
  const int n = 573, L = lmhls::RfmTraits<float, F32>::kPassLanes;
  const long padded = (n + L - 1) / L * L;
  const auto e1 = lmhls::rfm_stream_cycle_estimate<float, F32>(n, 3, 1, lmhls::RfmResidual::kSymmetric,
                                                               lmhls::RobustLoss::kNone, 1);
  const auto e3 = lmhls::rfm_stream_cycle_estimate<float, F32>(n, 3, 1, lmhls::RfmResidual::kSymmetric,
                                                               lmhls::RobustLoss::kNone, 3);
  EXPECT_EQ(e3.first[0] - e1.first[0], 2 * (padded - 1));
  EXPECT_EQ(e3.case1[0] - e1.case1[0], 2 * (padded - 1));
  EXPECT_EQ(e3.total - e1.total, 4 * 2 * (padded - 1));  // 1 first + 2 further case-1 + 1 case-2 passes
  const long pass = lmhls::dsp_of<F32>(lmhls::stream_datapath<F32>(lmhls::RfmResidual::kSymmetric,
                                                                   lmhls::RobustLoss::kNone).ops);
  const long cauchy = lmhls::dsp_of<F32>(lmhls::stream_measured<F32>().cauchy_cost.ops);
  EXPECT_EQ(e1.dsp - e3.dsp, pass + cauchy - (pass + 2) / 3 - (cauchy + 2) / 3);
}

// The shipped stream tops run their loops over matches at the smallest II at which every residual and loss
// arm fits the KC705's DSP48 by the model (hls/tops/shipped_tops.txt, MatchII), and the refinement's
// hardware figure is of that top.
TEST(RfmPartFit, TheShippedStreamTopsRunAtTheSmallestIiThatFits) {
  const int budget = lmhls::Kc705Memory::kDsp48Slices;
  const int ii_float = lmhls::device::rfm_top_for(lmhls::RfmArch::kStream, true, lmhls::device::Part::kKc705).match_ii;
  const int ii_double = lmhls::device::rfm_top_for(lmhls::RfmArch::kStream, false, lmhls::device::Part::kKc705).match_ii;
  EXPECT_EQ(ii_float, (lmhls::rfm_match_ii_that_fits<float, F32>(budget)));
  EXPECT_EQ(ii_double, (lmhls::rfm_match_ii_that_fits<double, F64>(budget)));
  EXPECT_LE((lmhls::rfm_stream_top_dsp<float, F32>(ii_float)), budget);
  EXPECT_LE((lmhls::rfm_stream_top_dsp<double, F64>(ii_double)), budget);
  if (ii_float > 1) {
    EXPECT_GT((lmhls::rfm_stream_top_dsp<float, F32>(ii_float - 1)), budget);
  }
  if (ii_double > 1) {
    EXPECT_GT((lmhls::rfm_stream_top_dsp<double, F64>(ii_double - 1)), budget);
  }
  for (const auto& top : lmhls::device::shipped_rfm_tops()) {
    if (top.arch == lmhls::RfmArch::kSeed) {
      EXPECT_EQ(top.match_ii, 1) << top.name << ": the seed model is of II 1";
    }
  }

  const lmhls::TwoView tv = lmhls::make_two_view(lmhls::TwoViewSpec{});
  for (auto prec : {lmhls::Precision::kFloat, lmhls::Precision::kDouble}) {
    lmhls::RefineOptions o;
    o.arch = lmhls::RfmArch::kStream;
    o.precision = prec;
    o.residual = lmhls::RfmResidual::kSampson;
    o.loss = lmhls::RobustLoss::kCauchy;
    const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, lmhls::eight_point_fundamental(tv.noisy), o);
    EXPECT_TRUE(r.hw_model.fits_part) << r.precision << ": " << r.hw_model.dsp_estimate << " DSP";
    EXPECT_LE(r.hw_model.dsp_estimate, budget);
  }
}

// Iterations (case 1, case 2) of the stream core on the synthetic sets of the end-to-end test.
TEST(StreamModelPin, IterationCountsOnTheSyntheticSets) {
  struct Row {
    int n;
    lmhls::Precision precision;
    lmhls::RfmResidual residual;
    int case1, case2;
  };
  using lmhls::Precision;
  using lmhls::RfmResidual;
  const Row rows[] = {
      {20, Precision::kDouble, RfmResidual::kSymmetric, 4, 0},  {20, Precision::kFloat, RfmResidual::kSymmetric, 2, 0},
      {96, Precision::kDouble, RfmResidual::kSymmetric, 4, 0},  {96, Precision::kFloat, RfmResidual::kSymmetric, 2, 0},
      {573, Precision::kDouble, RfmResidual::kSymmetric, 3, 0}, {573, Precision::kFloat, RfmResidual::kSymmetric, 2, 0},
      {2000, Precision::kDouble, RfmResidual::kSymmetric, 4, 0}, {2000, Precision::kFloat, RfmResidual::kSymmetric, 2, 0},
      {20, Precision::kDouble, RfmResidual::kSampson, 4, 0},    {20, Precision::kFloat, RfmResidual::kSampson, 2, 0},
      {96, Precision::kDouble, RfmResidual::kSampson, 4, 0},    {96, Precision::kFloat, RfmResidual::kSampson, 2, 0},
      {573, Precision::kDouble, RfmResidual::kSampson, 3, 0},   {573, Precision::kFloat, RfmResidual::kSampson, 2, 0},
  };
  for (const Row& r : rows) {
    lmhls::TwoViewSpec spec;
    spec.matches = r.n;
    spec.seed = static_cast<std::uint64_t>(r.n);
    const lmhls::TwoView tv = lmhls::make_two_view(spec);
    lmhls::RefineOptions o;
    o.arch = lmhls::RfmArch::kStream;
    o.precision = r.precision;
    o.residual = r.residual;
    const lmhls::RefineResult res = lmhls::refine_fundamental(tv.noisy, lmhls::eight_point_fundamental(tv.noisy), o);
    SCOPED_TRACE(std::to_string(r.n) + " " + res.precision);
    EXPECT_EQ(res.status, "converged");
    EXPECT_EQ(res.case1, r.case1);
    EXPECT_EQ(res.case2, r.case2);
    // The modeled run follows the same counts (first + (case1 - 1) case-1 + case2 case-2 iterations).
    EXPECT_GT(res.hw_model.cycles, 0);
  }
}

}  // namespace
