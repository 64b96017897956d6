// Cycle model of one SBA iteration, per step of Algorithm 1 (the shape of the seed's Table 1), derived
// from the kernels' schedules in this folder and the FPU table (hls/fpu/fpu_traits.hpp).
//
// Conventions (La, Lm, Ld, Ls = add, multiply, divide, square-root latencies of Fpu; L = accumulator lanes):
// - Streaming steps run one observation (or point, or block) per clock through a fully unrolled datapath:
//   pipelined_loop_cycles(depth, 1, trip) with depth the longest operator chain of the datapath.
// - Camera and tile sums (U_j, eps_a, e_j, S_jk) run one term per clock into L lanes, then drain the adder
//   and fold the lanes: ii * (terms - 1) + datapath depth + La + reduction_depth(L).
// - Point sums (V_i, eps_b, delta_b) run L points round-robin, one lane per point (normal_blocks.hpp):
//   L * (longest list of the group) clocks per group of L points, plus the write-out.
// - The S-tile engine folds its 81 cells kSTileFoldWidth per clock (STileFold), so each tile costs
//   terms + 81 / FoldWidth + fold depth cycles; tiles without a common point are never visited.
// - Sine and cosine (camera prologue of the projection) are counted as one divide latency each (a
//   CORDIC of the same depth); the finite-difference Jacobian mode is not modeled (analytic only).
// - The reduced camera solve (S delta_a = e) is modeled as the dense Cholesky kernel s_solve.hpp, whichever
//   solver the host actually used.
// MAC utilisation of the engine = useful MACs / (MAC units * engine cycles), with 243 = 81 cells x pnp
// multipliers and 243 useful MACs per term, i.e. terms / engine cycles.
#pragma once

#include "hls/fpu/cycle_model.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/s_solve.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

enum SbaStep : int {
  kStepProjection = 0,  // lines 1-2
  kStepJacobian,        // line 3
  kStepNormalBlocks,    // line 4: U, V, W
  kStepGradients,       // line 5: eps_a, eps_b
  kStepAugment,         // line 6
  kStepVInverse,        // V*^-1
  kStepY,               // line 9
  kStepSTiles,          // line 10
  kStepReducedRhs,      // line 11
  kStepSSolve,          // line 12 (dense Cholesky kernel s_solve.hpp; the host may use another solver)
  kStepBackSubstitution,  // line 13
  kSbaSteps
};

inline const char* sba_step_name(int s) {
  switch (s) {
    case kStepProjection: return "projection_error";
    case kStepJacobian: return "jacobian";
    case kStepNormalBlocks: return "u_v_w";
    case kStepGradients: return "eps_a_eps_b";
    case kStepAugment: return "augment";
    case kStepVInverse: return "v_inverse";
    case kStepY: return "y_blocks";
    case kStepSTiles: return "s_tiles";
    case kStepReducedRhs: return "e_rhs";
    case kStepSSolve: return "s_solve";
    case kStepBackSubstitution: return "back_substitution";
    default: return "?";
  }
}

struct SbaCycleReport {
  StageCycles<kSbaSteps> steps;
  long engine_cycles;  // == steps.cycles[kStepSTiles]
  long useful_macs;    // 243 per term
  int mac_units;       // 243
  double mac_utilisation;
  int engine_dsp;      // DSP48 estimate of the 9x9x3 MAC array (multipliers, adder trees, accumulators)
};

template <class Fpu>
struct SbaDepths {
  static constexpr long La = Fpu::kAddLatency, Lm = Fpu::kMulLatency, Ld = Fpu::kDivLatency,
                        Ls = Fpu::kSqrtLatency;
  static constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  static constexpr long kFold = La + FpuStructure<Fpu>::reduction_depth(L);  // drain + lane tree
  // theta^2, sqrt, sin/cos, a = s/theta, R entries
  static constexpr long kCameraPrologue = Lm + 2 * La + Ls + Ld + Ld + Lm + La;
  // P = R X + t, -1/P_z, p, rho, r, f r, x, error, |e|^2, cost accumulate
  static constexpr long kProjection = (Lm + 3 * La) + Ld + Lm + (Lm + La) + 2 * (Lm + La) + Lm + Lm + La +
                                      (Lm + La) + La;
  // projection up to r, then dx/dp, D, -[q]x J_l, A = D (G J_l)
  static constexpr long kJacobian = (Lm + 3 * La) + Ld + Lm + (Lm + La) + 2 * (Lm + La) + (Lm + La + Lm) +
                                    (Lm + La) + (Lm + 2 * La) + (Lm + 2 * La);
  static constexpr long kGramTerm = Lm + La;  // M[r] M[c] + M[N+r] M[N+c]
  static constexpr long kW = Lm + La;
  static constexpr long kVInverse = (Lm + La) + (Lm + 2 * La) + Ld + Lm;  // cofactors, det, 1/det, scale
  static constexpr long kY = Lm + 2 * La;
  static constexpr long kSTerm = Lm + 2 * La;          // 3-term product sum of a cell
  static constexpr long kRhsTerm = Lm + 2 * La;        // Y[r,:] . eps_b
  static constexpr long kBackSubTerm = Lm + 4 * La;    // 9-term W^T delta_a column sum
  static constexpr long kBackSubSolve = La + Lm + 2 * La;  // eps_b - sum, V^-1 * rhs
};

// Cycles of one tile sum of `terms` terms (0 terms: nothing to do).
template <class Fpu>
constexpr long tile_sum_cycles(long terms, long term_depth) {
  return terms <= 0 ? 0
                    : accumulator_ii<Fpu>(FpuStructure<Fpu>::kAccumulatorLanes) * (terms - 1) + term_depth +
                          SbaDepths<Fpu>::kFold;
}

// One group of L points in the round-robin schedule of compute_v / compute_eps_b / back_substitution:
// L * kmax pipelined trips (a lane per point), then L results through a write stage of depth out_depth.
template <class Fpu>
constexpr long point_group_cycles(long kmax, long term_depth, long out_depth) {
  return pipelined_loop_cycles(term_depth + Fpu::kAddLatency, 1,
                               FpuStructure<Fpu>::kAccumulatorLanes * kmax) +
         pipelined_loop_cycles(out_depth, 1, FpuStructure<Fpu>::kAccumulatorLanes);
}

// Dense Cholesky solve of a dim x dim S (s_solve.hpp): per column j, the pivot's inner product of length j,
// square root and reciprocal, then ceil((dim - 1 - j) / RowUnroll) passes of RowUnroll side-by-side inner
// products of length j (subtract, scale); then the two triangular solves, one inner product per row.
template <class Fpu, int RowUnroll = kSSolveRowUnroll>
long s_solve_cycles(int dim) {
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  long cycles = 0;
ModelSolveColumns:
  for (int j = 0; j < dim; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=9 max=9216
    const long dot = inner_product_cycles<Fpu>(j, L);
    const long passes = (dim - 1 - j + RowUnroll - 1) / RowUnroll;
    cycles += dot + Fpu::kAddLatency + Fpu::kSqrtLatency + Fpu::kDivLatency;
    cycles += passes * (dot + Fpu::kAddLatency + Fpu::kMulLatency);
    cycles += 2 * (dot + Fpu::kAddLatency + Fpu::kDivLatency);  // forward and backward row of length ~j
  }
  return cycles;
}

// One LM iteration (the full Algorithm 1 pass) on a problem with the given layout arrays.
// DSP48E1 slices of the seed's board part (Kintex-7 XC7K325T on the KC705), the budget the engine variant
// below is sized for.
constexpr int kKc705Dsp = 840;

template <class Fpu, int FoldWidth = kSTileFoldWidth, int TermII = 1>
SbaCycleReport sba_iteration_cycles(int m, int n, const int* cam_ptr, const int* point_ptr, int num_pairs,
                                    const int* pair_ptr) {
  using Dp = SbaDepths<Fpu>;
  SbaCycleReport rep;
  rep.steps.clear();
  const long nnz = cam_ptr[m];
  long proj = 0, jac = 0, u = 0, ea = 0, rhs = 0;
ModelCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=65536
    const long nj = cam_ptr[j + 1] - cam_ptr[j];
    proj += Dp::kCameraPrologue + pipelined_loop_cycles(Dp::kProjection, 1, nj);
    jac += Dp::kCameraPrologue + pipelined_loop_cycles(Dp::kJacobian, 1, nj);
    u += tile_sum_cycles<Fpu>(nj, Dp::kGramTerm);
    ea += tile_sum_cycles<Fpu>(nj, Dp::kGramTerm);
    rhs += tile_sum_cycles<Fpu>(nj, Dp::kRhsTerm) + Dp::La;
  }
  long v = 0, eb = 0, bs = 0;
ModelPointGroups:
  for (int g = 0; g < n; g += Dp::L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=16777216
    long kmax = 0;
  ModelGroupLength:
    for (int l = 0; l < Dp::L && g + l < n; ++l) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=8
      const long len = point_ptr[g + l + 1] - point_ptr[g + l];
      kmax = len > kmax ? len : kmax;
    }
    v += point_group_cycles<Fpu>(kmax, Dp::kGramTerm, 1);
    eb += point_group_cycles<Fpu>(kmax, Dp::kGramTerm, 1);
    bs += point_group_cycles<Fpu>(kmax, Dp::kBackSubTerm, Dp::kBackSubSolve);
  }
  long s = 0, terms = 0;
ModelPairs:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=16777216
    const long t = pair_ptr[p + 1] - pair_ptr[p];
    terms += t;
    constexpr int lanes = s_tile_lanes<Fpu, TermII>();
    const long tile_terms = t <= 0 ? 0
                                   : TermII * (t - 1) + Dp::kSTerm + Dp::La + FpuStructure<Fpu>::reduction_depth(lanes);
    s += tile_terms + pipelined_loop_cycles(Dp::La + FpuStructure<Fpu>::reduction_depth(lanes) + Dp::La, 1,
                                            kUBlock / FoldWidth);
  }
  rep.steps.cycles[kStepProjection] = proj;
  rep.steps.cycles[kStepJacobian] = jac;
  rep.steps.cycles[kStepNormalBlocks] = u + v + pipelined_loop_cycles(Dp::kW, 1, nnz);
  rep.steps.cycles[kStepGradients] = ea + eb;
  rep.steps.cycles[kStepAugment] = pipelined_loop_cycles(Dp::La + Fpu::kCmpLatency + Dp::Lm, 1, m) +
                                   pipelined_loop_cycles(Dp::La + Fpu::kCmpLatency + Dp::Lm, 1, n);
  rep.steps.cycles[kStepVInverse] = pipelined_loop_cycles(Dp::kVInverse, 1, n);
  rep.steps.cycles[kStepY] = pipelined_loop_cycles(Dp::kY, 1, nnz);
  rep.steps.cycles[kStepSTiles] = s;
  rep.steps.cycles[kStepReducedRhs] = rhs;
  rep.steps.cycles[kStepSSolve] = s_solve_cycles<Fpu>(kCnp * m);
  rep.steps.cycles[kStepBackSubstitution] = bs;
  rep.engine_cycles = s;
  rep.mac_units = (kUBlock * kPnp + TermII - 1) / TermII;
  rep.useful_macs = terms * kUBlock * kPnp;
  rep.mac_utilisation = s > 0 ? static_cast<double>(rep.useful_macs) / (static_cast<double>(rep.mac_units) * s) : 0.0;
  // 243 / TermII multipliers and as many adders (81 cells x (2 adders of the 3-term tree + 1 accumulator
  // adder), shared TermII ways), and FoldWidth fold trees of lanes - 1 adders plus a U* subtractor each.
  rep.engine_dsp = rep.mac_units * (Fpu::kMulDsp + Fpu::kAddDsp) +
                   FoldWidth * s_tile_lanes<Fpu, TermII>() * Fpu::kAddDsp;
  return rep;
}

}  // namespace sba
}  // namespace lmhls
