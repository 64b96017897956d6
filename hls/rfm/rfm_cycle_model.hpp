// Cycle and DSP model of the RFM kernel, per LM stage, for both architectures.
//
// Every stage's cycles are written from its code's schedule with the primitives of hls/fpu/cycle_model.hpp
// and the Fpu table; the LM core then runs (seed Table 6)
//   iteration 0:       stages 1, 4, 5, 6, 7, 8
//   case 1 iteration:  stages 1 2 3 4 5 6 7 8
//   case 2 iteration:  stages 1 2 6 7 8
// so a run of c1 case-1 and c2 case-2 iterations (c1 includes iteration 0) costs
//   first + (c1 - 1) * case1 + c2 * case2.
//
// Architecture `seed` reproduces the published hardware (Lee & Jeong 2014):
//   correction (3x3 SVD) 2975 cycles, constant (§IV.4, Fig. 10);
//   residual operator: one match every 7 cycles, first result after 273 (§IV.4, Fig. 11);
//   Jacobian: three-stage pipeline correction -> residual -> difference over the 8 parameters (Fig. 4),
//     so P - 1 parameters cost the slowest stage each and the first the whole pipeline;
//   J^T J and J^T f: one inner-product unit, one input per clock into L = adder-latency lanes (Fig. 5-6),
//     P(P+1)/2 + P inner products one after the other (Table 4);
//   equation solver and LM control (stages 2, 6, 7, 8): not described as pipelined in the seed; Table 10
//     lists 64-bit adders, multipliers and dividers, so we model them as double-precision operators from
//     the FPU table, each waiting for the result of the previous one (derived, not stated);
//   DSP: the operator inventory of the seed's Table 10 (23/17 single and 27/31 double adders/multipliers)
//     priced by the FPU table — 519 DSP, which equals the seed's Table 5.
// Architecture `stream` is this project's: one fused II = 1 pass per iteration (stages 1, 4, 5) whose
// depth and operators are measured by running the datapath code on Timed<Fpu>, then the 7x7 LDL^T solve.
#pragma once

#include "hls/fpu/cycle_model.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/fpu/timed_scalar.hpp"
#include "hls/rfm/rfm_objective_stream.hpp"
#include "hls/rfm/rfm_types.hpp"

namespace lmhls {

constexpr int kRfmStageCount = 8;
constexpr const char* kRfmStageNames[kRfmStageCount] = {
    "1_evaluate", "2_gain_ratio", "3_accept", "4_jacobian", "5_normal_equations", "6_damping", "7_solve", "8_stop"};

struct RfmCycleEstimate {
  long first[kRfmStageCount];  // iteration 0
  long case1[kRfmStageCount];  // one case-1 iteration
  long case2[kRfmStageCount];  // one case-2 iteration
  long per_stage[kRfmStageCount];  // summed over the run
  StepRoofline load;  // matches from external memory into the on-chip buffer, once per run
  long bram18k;       // on-chip match (and residual) buffers, BRAM18K blocks
  long total;         // load + every stage of the run
  int dsp;
};

// Published figures of the seed's hardware.
struct SeedHardware {
  static constexpr long kCorrectionCycles = 2975;  // §IV.4
  static constexpr long kResidualII = 7;           // §IV.4
  static constexpr long kResidualLatency = 273;    // §IV.4
  static constexpr int kParams = 8;                // J is m x 8 (§V.3)
  // Table 10, operators of the seed's design.
  static constexpr int kAdders32 = 23, kMultipliers32 = 17, kDividers32 = 1, kRoots32 = 2;
  static constexpr int kAdders64 = 27, kMultipliers64 = 31, kDividers64 = 5, kRoots64 = 5;
};

// Sequential (unpipelined) schedules of the small dense steps: every operation waits for the previous.
template <class Fpu>
constexpr long sequential_row_reduction_cycles(int P) {
  long c = 0;
  for (int j = 0; j < P; ++j) {
    const long rows = P - j - 1;
    c += rows * Fpu::kCmpLatency + Fpu::kDivLatency;                       // pivot search, reciprocal
    c += rows * (Fpu::kMulLatency + (P - j + 1) * (Fpu::kMulLatency + Fpu::kAddLatency));  // eliminate
  }
  for (int i = 0; i < P; ++i) c += (P - i - 1) * (Fpu::kMulLatency + Fpu::kAddLatency) + Fpu::kDivLatency;
  return c;
}

template <class Fpu>
constexpr long sequential_dot_cycles(int terms) {
  return terms * (Fpu::kMulLatency + Fpu::kAddLatency);
}

// LDL^T of ldlt_solve.hpp as its loops are written: each inner sum is a pipelined loop whose running sum is
// a dependent chain (the products, then one adder latency per term); the rows of a column (LdltRows), the
// columns and the rows of both substitutions run one after another, one clock of loop control each.
template <class Fpu>
constexpr long ldlt_cycles(int P) {
  long c = Fpu::kAddLatency;  // A + mu I
  for (int j = 0; j < P; ++j) {
    const long chain = j * Fpu::kAddLatency + 2 * Fpu::kMulLatency;
    c += chain + Fpu::kDivLatency + 1;                         // d_j, 1/d_j
    c += long(P - j - 1) * (chain + Fpu::kMulLatency + 1);  // L_ij, row after row
  }
  for (int i = 0; i < P; ++i) c += i * Fpu::kAddLatency + Fpu::kMulLatency + 1;                  // forward
  for (int i = 0; i < P; ++i) c += (P - i - 1) * Fpu::kAddLatency + 2 * Fpu::kMulLatency + 1;  // backward
  return c;
}

// Unrolled P-term dot product: multipliers in parallel, then an adder tree.
template <class Fpu>
constexpr long tree_dot_cycles(int P) {
  return Fpu::kMulLatency + ceil_log2(P) * Fpu::kAddLatency;
}

// Memory side of the RFM tops (hls/tops/rfm_*, hls/fpu/memory_model.hpp). The matches cross the one
// 512-bit bundle gmem once per run, n x 4 scalars, one word per clock (load_match_words, II = 1, a few
// clocks of pipeline depth); every LM iteration after that reads only the on-chip buffer, so the
// iterations move no external bytes and are compute-bound by construction. The load is the larger of its
// schedule, its port's words and the board's sustained DDR bandwidth (Mem, default Kc705Memory) at the
// kernel clock. `block`: the buffer's padding unit (the stream pass's lanes; the seed's is one word), whose
// remaining words the padding loop zeroes one per clock after the words are read.
template <class T, class Mem = Kc705Memory>
inline StepRoofline rfm_load_roofline(int n, double clock_mhz, int block = RfmMatchWord<T>::kMatchesPerWord) {
  const long bytes = long(n) * 4 * long(sizeof(T));
  const int words = rfm_match_words<T>(n), padded_words = round_up_to(n, block) / RfmMatchWord<T>::kMatchesPerWord;
  StepRoofline r;
  r.compute_cycles = pipelined_loop_cycles(4, 1, words)                  // read, select, finite test, store
                     + pipelined_loop_cycles(1, 1, padded_words - words);  // zero the padding
  r.port_cycles = port_cycles(bytes, kRfmMatchWordBytes * 8);
  r.dram_cycles = dram_cycles<Mem>(bytes, clock_mhz);
  return r;
}

constexpr int kRfmShippedMaxMatches = 1024;  // hls/tops/rfm_lm_*_m1024

// BRAM18K blocks of the on-chip buffers of MaxMatches matches: four coordinate arrays, each split into
// `banks` (the load's cyclic partitioning), plus the stream architecture's residual buffer, plus the read
// buffer of the tops' gmem port (16 requests x 16 beats of 512 bits, hls/tops/templates/rfm_lm.cpp.in).
template <class T, class Mem = Kc705Memory>
constexpr long rfm_buffer_bram18k(int max_matches, int banks, bool residual_buffer) {
  return 4 * bram18k_blocks(max_matches, 8 * int(sizeof(T)), banks) +
         (residual_buffer ? bram18k_blocks(max_matches, 8 * int(sizeof(T)), 1) : 0) +
         axi_port_buffer_bram18k(Mem::kAxiReadOutstanding, Mem::kAxiReadBurst, kRfmMatchWordBytes * 8);
}

inline void rfm_sum_run(RfmCycleEstimate& e, int case1, int case2) {
  e.total = e.load.cycles();
SumRunStages:
  for (int s = 0; s < kRfmStageCount; ++s) {
    e.per_stage[s] = (case1 > 0 ? e.first[s] + long(case1 - 1) * e.case1[s] : 0) + long(case2) * e.case2[s];
    e.total += e.per_stage[s];
  }
}

template <class T, class Fpu, class Mem = Kc705Memory>
inline RfmCycleEstimate rfm_seed_cycle_estimate(int n, int case1, int case2) {
  using Fpu64 = Kintex7Fpu200<double>;  // the seed's LM control precision (Table 10); same part and clock
  using H = SeedHardware;
  constexpr int P = H::kParams;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  const long residual = pipelined_loop_cycles(H::kResidualLatency, H::kResidualII, n);
  const long evaluate = H::kCorrectionCycles + residual;
  const long difference = Fpu::kDivLatency + pipelined_loop_cycles(Fpu::kAddLatency + Fpu::kMulLatency, 1, n);
  long slowest = H::kCorrectionCycles;
  if (residual > slowest) slowest = residual;
  if (difference > slowest) slowest = difference;
  const long jacobian = H::kCorrectionCycles + residual + difference + (P - 1) * slowest;
  const long normal = long(P * (P + 1) / 2 + P) * inner_product_cycles<Fpu>(n, L);
  const long gain = inner_product_cycles<Fpu>(n, L) + sequential_dot_cycles<Fpu64>(P) + Fpu64::kAddLatency +
                    Fpu64::kDivLatency;
  const long accept = pipelined_loop_cycles(1, 1, n + 9);
  const long damping_first = P * Fpu64::kCmpLatency + Fpu64::kMulLatency;
  const long damping = 4 * Fpu64::kMulLatency + 2 * Fpu64::kAddLatency + Fpu64::kCmpLatency;
  const long solve = P * Fpu64::kAddLatency + sequential_row_reduction_cycles<Fpu64>(P);
  const long stop = sequential_dot_cycles<Fpu64>(P) + Fpu64::kSqrtLatency + Fpu64::kMulLatency +
                    Fpu64::kAddLatency + Fpu64::kCmpLatency;

  RfmCycleEstimate e{};
  const long first[kRfmStageCount] = {evaluate, 0, 0, jacobian, normal, damping_first, solve, stop};
  const long c1[kRfmStageCount] = {evaluate, gain, accept, jacobian, normal, damping, solve, stop};
  const long c2[kRfmStageCount] = {evaluate, gain, 0, 0, 0, damping, solve, stop};
SeedStageTable:
  for (int s = 0; s < kRfmStageCount; ++s) {
    e.first[s] = first[s];
    e.case1[s] = c1[s];
    e.case2[s] = c2[s];
  }
  e.load = rfm_load_roofline<T, Mem>(n, Fpu::kClockMHz);
  e.bram18k = rfm_buffer_bram18k<T>(kRfmShippedMaxMatches, RfmMatchWord<T>::kMatchesPerWord, false);
  rfm_sum_run(e, case1, case2);
  using F32 = Kintex7Fpu200<float>;
  e.dsp = H::kAdders32 * F32::kAddDsp + H::kMultipliers32 * F32::kMulDsp + H::kDividers32 * F32::kDivDsp +
          H::kRoots32 * F32::kSqrtDsp + H::kAdders64 * Fpu64::kAddDsp + H::kMultipliers64 * Fpu64::kMulDsp +
          H::kDividers64 * Fpu64::kDivDsp + H::kRoots64 * Fpu64::kSqrtDsp;
  return e;
}

// Depth and operator counts of one clock of the stream architecture's fused pass, measured by running
// stream_accumulate_match on Timed<Fpu> with a representative, well-conditioned match.
template <class Fpu>
struct StreamDatapath {
  long depth;
  OpCounts ops;
};

template <class Fpu>
inline StreamDatapath<Fpu> measure_stream_datapath(RfmResidual kind, RobustLoss loss) {
  using X = Timed<Fpu>;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  const double c = 0.8, s = 0.6;  // a rotation that leaves no entry zero
  X U[3][3] = {{c, -s * c, s * s}, {s, c * c, -c * s}, {0.0, s, c}};
  X V[3][3] = {{c, 0.0, s}, {s * s, c, -s * c}, {-c * s, s, c * c}};
  const X sv(0.5), w1(1.0), w2(1.0), iw1(1.0), iw2(1.0), scale(1.0);
  X acc[kStreamSums][L];
MeasureClear:
  for (int k = 0; k < kStreamSums; ++k)
  MeasureClearLanes:
    for (int j = 0; j < L; ++j) acc[k][j] = X(0.0);
  const OpCounts before = X::counts();
  stream_accumulate_match<X, L>(U, V, sv, kind, w1, w2, iw1, iw2, X(0.3), X(-0.7), X(0.4), X(-0.6), true, loss,
                                scale, 0, acc);
  StreamDatapath<Fpu> d;
  d.ops = X::counts() - before;
  // The first term of every sum entered lane 0; its ready time is the depth of that sum's path.
  long depth = 0;
MeasureDepth:
  for (int k = 0; k < kStreamSums; ++k) depth = acc[k][0].t > depth ? acc[k][0].t : depth;
  d.depth = depth;
  return d;
}

// The Cauchy cost pass (RfmStreamObjective::cauchy_cost): rho(f^2) of each stored residual into Lanes
// partial sums, one match per clock; its depth and operators measured on Timed<Fpu> like the fused pass.
template <class Fpu>
inline StreamDatapath<Fpu> measure_cauchy_cost_pass() {
  using X = Timed<Fpu>;
  const X f(0.3), scale(0.5), partial(0.0);
  const OpCounts before = X::counts();
  const X sum = partial + robust_rho(RobustLoss::kCauchy, X(f * f), scale);
  StreamDatapath<Fpu> d;
  d.ops = X::counts() - before;
  d.depth = sum.t;
  return d;
}

// Every measurement of the stream architecture: the fused pass per (residual, loss) and the Cauchy cost pass.
template <class Fpu>
struct StreamMeasured {
  StreamDatapath<Fpu> pass[2][3];  // [RfmResidual][RobustLoss]
  StreamDatapath<Fpu> cauchy_cost;
};

template <class Fpu>
inline StreamMeasured<Fpu> measure_stream() {
  StreamMeasured<Fpu> m;
MeasureResiduals:
  for (int k = 0; k < 2; ++k)
  MeasureLosses:
    for (int l = 0; l < 3; ++l) m.pass[k][l] = measure_stream_datapath<Fpu>(RfmResidual(k), RobustLoss(l));
  m.cauchy_cost = measure_cauchy_cost_pass<Fpu>();
  return m;
}

// Measured once, at first use, by one static: its initialisation is thread-safe and nothing else runs the
// operator counters, so concurrent refinements never touch them together.
template <class Fpu>
inline const StreamMeasured<Fpu>& stream_measured() {
  static const StreamMeasured<Fpu> m = measure_stream<Fpu>();
  return m;
}

template <class Fpu>
inline const StreamDatapath<Fpu>& stream_datapath(RfmResidual kind, RobustLoss loss) {
  return stream_measured<Fpu>().pass[int(kind)][int(loss)];
}

// DSP48 of the stream architecture's datapath with its loops over matches at match_ii clocks per match: the
// fused pass's and the Cauchy cost pass's operators, each shared match_ii ways (an estimate, not a synthesis
// result), and the control and solver's one multiplier, adder, divider and square root with the fold's
// L - 1 adders. The top has every residual and loss arm, so its figure is the largest over them.
template <class T, class Fpu>
inline int rfm_stream_dsp(RfmResidual kind, RobustLoss loss, int match_ii) {
  constexpr int L = RfmTraits<T, Fpu>::kPassLanes;
  OpCounts shared;
  shared.add = 1 + (L - 1);
  shared.mul = 1;
  shared.div = 1;
  shared.sqrt = 1;
  const long pass = dsp_of<Fpu>(stream_datapath<Fpu>(kind, loss).ops);
  const long cauchy = dsp_of<Fpu>(stream_measured<Fpu>().cauchy_cost.ops);
  return int((pass + match_ii - 1) / match_ii + (cauchy + match_ii - 1) / match_ii + dsp_of<Fpu>(shared));
}

template <class T, class Fpu>
inline int rfm_stream_top_dsp(int match_ii) {
  int most = 0;
TopDspResiduals:
  for (int k = 0; k < 2; ++k)
  TopDspLosses:
    for (int l = 0; l < 3; ++l) {
      const int d = rfm_stream_dsp<T, Fpu>(RfmResidual(k), RobustLoss(l), match_ii);
      most = d > most ? d : most;
    }
  return most;
}

// The smallest II (1 .. 16) at which a stream top fits a part of `dsp_budget` DSP48 by the model above; 0
// if none does. The shipped stream tops' kMatchII is this for the KC705 (ctest RfmPartFit).
template <class T, class Fpu>
inline int rfm_match_ii_that_fits(int dsp_budget) {
MatchIiSearch:
  for (int ii = 1; ii <= 16; ++ii)
    if (rfm_stream_top_dsp<T, Fpu>(ii) <= dsp_budget) return ii;
  return 0;
}

template <class T, class Fpu, class Mem = Kc705Memory>
inline RfmCycleEstimate rfm_stream_cycle_estimate(int n, int case1, int case2, RfmResidual kind = RfmResidual::kSymmetric,
                                                  RobustLoss loss = RobustLoss::kNone, int match_ii = 1) {
  constexpr int P = kStreamParams;
  constexpr int L = RfmTraits<T, Fpu>::kPassLanes;  // the fused pass's lanes (rfm_traits.hpp)
  const StreamDatapath<Fpu>& d = stream_datapath<Fpu>(kind, loss);
  // The pass as written in rfm_objective_stream.hpp: the fused loop over the matches padded to whole
  // blocks of L, one per clock; StreamReduceSums, the kStreamSums lane sets folded by one L-input adder
  // tree, a sum per clock; StreamUnpackRows/Columns, one clock per entry of A and per row; with the Cauchy
  // loss, cauchy_cost's second pass over the stored residuals and its final fold. The two loops over
  // matches take match_ii clocks per match.
  const long padded = ceil_div(n, L) * L;
  const long tree = FpuStructure<Fpu>::reduction_depth(L);
  long pass = pipelined_loop_cycles(d.depth, match_ii, padded) +
              pipelined_loop_cycles(tree + 1, 1, kStreamSums) + kStreamUpper + 2 * P;
  const StreamDatapath<Fpu>& cauchy = stream_measured<Fpu>().cauchy_cost;
  if (loss == RobustLoss::kCauchy) pass += pipelined_loop_cycles(cauchy.depth, match_ii, padded) + tree;
  const long gain = tree_dot_cycles<Fpu>(P) + Fpu::kAddLatency + Fpu::kDivLatency;  // h^T (mu h - g), rho
  const long accept = 1;  // state and A/g buffers swap
  const long damping_first = ceil_log2(P) * Fpu::kCmpLatency + Fpu::kMulLatency;
  const long damping = 4 * Fpu::kMulLatency + 2 * Fpu::kAddLatency + Fpu::kCmpLatency;
  const long solve = ldlt_cycles<Fpu>(P);
  const long retract = 3 * Fpu::kMulLatency + 2 * Fpu::kAddLatency + Fpu::kDivLatency;  // Cayley R, U R
  // Precision-aware stop (stage8_stop.hpp): the step norm against eps_x (||x|| + eps_x) and the predicted
  // decrease h^T (mu h - g) in parallel, then the comparisons; delta_C depends only on the cost and is
  // computed while stage 7 solves, so it adds nothing here.
  const long step_path = tree_dot_cycles<Fpu>(P) + Fpu::kSqrtLatency + Fpu::kMulLatency;
  const long predicted_path = Fpu::kMulLatency + Fpu::kAddLatency + tree_dot_cycles<Fpu>(P);
  const long stop = (step_path > predicted_path ? step_path : predicted_path) + 2 * Fpu::kCmpLatency;

  RfmCycleEstimate e{};
  // Stages 4 and 5 are inside stage 1's pass; stage 1 of a later iteration also retracts x (+) h.
  const long first[kRfmStageCount] = {pass, 0, 0, 0, 0, damping_first, solve, stop};
  const long c1[kRfmStageCount] = {retract + pass, gain, accept, 0, 0, damping, solve, stop};
  const long c2[kRfmStageCount] = {retract + pass, gain, 0, 0, 0, damping, solve, stop};
StreamStageTable:
  for (int s = 0; s < kRfmStageCount; ++s) {
    e.first[s] = first[s];
    e.case1[s] = c1[s];
    e.case2[s] = c2[s];
  }
  e.load = rfm_load_roofline<T, Mem>(n, Fpu::kClockMHz, L);
  e.bram18k = rfm_buffer_bram18k<T>(kRfmShippedMaxMatches, RfmMatchWord<T>::kMatchesPerWord, true);
  rfm_sum_run(e, case1, case2);
  // The Cauchy cost pass's operators are counted whatever loss a run selects: the top has that loop, as
  // its datapath has every arm.
  e.dsp = rfm_stream_dsp<T, Fpu>(kind, loss, match_ii);
  return e;
}

// match_ii: the stream top's clocks per match (its kMatchII); the seed tops run their loops at II 1. Mem: the
// part whose memory delivers the matches (memory_model.hpp).
template <class T, RfmArch A, class Fpu, class Mem = Kc705Memory>
inline RfmCycleEstimate rfm_cycle_estimate(int n, int case1, int case2, RfmResidual kind = RfmResidual::kSymmetric,
                                           RobustLoss loss = RobustLoss::kNone, int match_ii = 1) {
  if (A == RfmArch::kSeed) return rfm_seed_cycle_estimate<T, Fpu, Mem>(n, case1, case2);
  return rfm_stream_cycle_estimate<T, Fpu, Mem>(n, case1, case2, kind, loss, match_ii);
}

}  // namespace lmhls
