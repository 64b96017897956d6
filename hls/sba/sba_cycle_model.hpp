// Cycle model of one SBA iteration, per step of Algorithm 1 (the shape of the seed's Table 1), derived
// from the kernels' schedules in this folder and the FPU table (hls/fpu/fpu_traits.hpp).
//
// Conventions (La, Lm, Ld, Ls = add, multiply, divide, square-root latencies of Fpu; L = accumulator lanes):
// - Steps without a top (projection, Jacobian) run one observation (or point, or block) per clock
//   through a fully unrolled datapath: pipelined_loop_cycles(depth, 1, trip) with depth the longest
//   operator chain of the datapath.
// - Steps with a top are priced as the top's loops run (the *_packed_cost functions below): each loop
//   (Lat + depth) + II (trips - 1) at its II, camera sums into L rotating lanes and a fold, point sums in
//   groups of L points round-robin (L x the group's longest list trips, point_group_trips).
// - The S-tile engine folds its 81 cells kSTileFoldWidth per clock (STileFold), so each tile costs
//   terms + 81 / FoldWidth + fold depth cycles; tiles without a common point are never visited.
// - Sine and cosine (camera prologue of the projection) are counted as one divide latency each (a
//   CORDIC of the same depth); the finite-difference Jacobian mode is not modeled (analytic only).
// - The reduced camera solve (S delta_a = e) is modeled as the dense Cholesky kernel s_solve.hpp, whichever
//   solver the host actually used.
// MAC utilisation of the engine = useful MACs / (MAC units * modeled engine cycles), with 243 = 81 cells x
// pnp multipliers and 243 useful MACs per term.
//
// Memory (hls/fpu/memory_model.hpp, part Mem = Kc705Memory by default): every step is a roofline, the
// larger of its compute schedule above and the time its bytes need over its m_axi bundles (512-bit words,
// one bundle per stream, one word per clock) and over the part's DRAM (sequential streams at
// Mem::kEfficiency, gathers -- one access per element at a data-dependent address, whole 64-byte DRAM
// bursts -- at Mem::kGatherEfficiency). A step of several kernels or phases that run one after the other
// costs the sum of its phases' maxima. s = sizeof(scalar), indices 4 bytes. Bytes per phase:
//   projection_error  cameras 9ms, cam_ptr 4(m+1), obs_point 4nnz, measured 2nnz s, error out 2nnz s (streams);
//                     point parameters 3s per observation (gather)
//   jacobian          cameras 9ms, cam_ptr 4(m+1), obs_point 4nnz, A out 18nnz s, B out 6nnz s; points 3s (gather)
//   camera_blocks     the packed top's streams (camera_blocks_packed, below)
//   point_blocks      the packed top's streams (point_blocks_packed, below)
//   augment           none of its own: the inverse top damps V as it reads it, the S-tile top U as it
//                     loads a row (augment.hpp, damped_diagonal), each at its own step's price
//   v_inverse         the packed top's streams (v_inverse_packed, below)
//   y_blocks          the packed top's streams (y_blocks_packed, below)
//   s_tiles           the packed engine's streams (s_tile_engine_packed, below)
//   e_rhs             the packed top's streams (reduced_rhs_packed, below)
//   s_solve           S tiles 81Ps, e 9ms, delta_a out 9ms; the dense (9m)^2 matrix stays on chip
//   back_substitution the packed top's streams (back_substitution_packed, below)
// The projection, the Jacobian and the solve are modeled as if each had a top of that shape; the camera
// blocks (hls/tops/sba_camblocks_*), the point blocks (sba_ptblocks_*), the inverses with the points'
// damping (sba_vinv_*), the Y blocks (sba_yblocks_*), the S-tile engine with the cameras' damping
// (sba_stile_*), the right-hand side (sba_erhs_*) and the back substitution (sba_backsub_*) have one, so
// only their figures describe code in this repository.
#pragma once

#include "hls/fpu/cycle_model.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/jacobian_records.hpp"
#include "hls/sba/point_blocks.hpp"
#include "hls/sba/cost_sum.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/s_solve.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/sba_layout.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"

namespace lmhls {
namespace sba {

enum SbaStep : int {
  kStepProjection = 0,  // lines 1-2
  kStepJacobian,        // line 3
  kStepCameraBlocks,    // lines 4-5 by camera: U, W, eps_a
  kStepPointBlocks,     // lines 4-5 by point: V, eps_b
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
    case kStepCameraBlocks: return "camera_blocks";
    case kStepPointBlocks: return "point_blocks";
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
  StageCycles<kSbaSteps> steps;  // modeled cycles per step (== cost[s].cycles): what the iteration takes
  StepCost cost[kSbaSteps];      // per step: compute, port and DRAM terms, bytes, BRAM18K
  const char* name[kSbaSteps];   // step names (sba_step_name; replace_step may rename the solve)
  long engine_cycles;  // compute schedule of the S-tile engine alone (if every byte arrived in time)
  long useful_macs;    // 243 per term
  int mac_units;       // 243 / TermII
  double mac_utilisation;  // useful MACs / (mac_units * steps.cycles[kStepSTiles])
  int engine_dsp;      // DSP48 estimate of the 9x9x3 MAC array (multipliers, adder trees, accumulators)
  // On-chip buffers of the whole design: every step's summed (the tops of one design hold theirs at once;
  // a step without a top is counted as if it had one).
  long bram18k_design;
};

// Replaces one step's cost (e.g. the reduced solve by the solver the run used: the PCG model) and
// keeps the per-step cycles and the total consistent. `step_name` may be null (name kept).
inline void replace_step(SbaCycleReport& rep, int step, const StepCost& c, const char* step_name) {
  rep.cost[step] = c;
  rep.steps.cycles[step] = c.cycles;
  if (step_name) rep.name[step] = step_name;
  rep.bram18k_design = 0;
ReplaceStepBram:
  for (int s = 0; s < kSbaSteps; ++s) rep.bram18k_design += rep.cost[s].bram18k;
}

// Scalar type of an FPU table (bytes per value moved); a user's own table defaults to double.
template <class Fpu>
struct FpuScalar {
  typedef double type;
};
template <class T>
struct FpuScalar<Kintex7Fpu200<T> > {
  typedef T type;
};

// Bytes one phase moves, per stream (every stream its own m_axi bundle, one word per clock), and the
// phase's roofline against bundle widths and DRAM.
// Each bundle's channel time is kept in bytes at full efficiency (sequential bytes / e, burst bytes / e_g,
// both over e), so the phase's DRAM term is max(busiest, sum / channels) of them (memory_model.hpp).
template <class Mem>
struct PhaseTraffic {
  long port_words;    // busiest bundle, words
  long seq_bytes;     // sequential streams, all bundles
  long burst_bytes;   // gathers, whole DRAM bursts
  double busiest;     // the busiest bundle's bytes weighted by 1 / efficiency
  PhaseTraffic() : port_words(0), seq_bytes(0), burst_bytes(0), busiest(0) {}
  void stream(long bytes, int width_bits = Mem::kMaxAxiWordBits) {
    if (bytes <= 0) return;
    const long w = port_cycles(bytes, width_bits);
    if (w > port_words) port_words = w;
    seq_bytes += bytes;
    note_bundle(static_cast<double>(bytes) / Mem::kEfficiency);
  }
  // `accesses` reads of `bytes_each` bytes at data-dependent, word-aligned addresses.
  void gather(long accesses, long bytes_each, int width_bits = Mem::kMaxAxiWordBits) {
    if (accesses <= 0) return;
    const long w = accesses * port_cycles(bytes_each, width_bits);
    if (w > port_words) port_words = w;
    const long b = gather_bytes<Mem>(accesses, bytes_each);
    burst_bytes += b;
    note_bundle(static_cast<double>(b) / Mem::kGatherEfficiency);
  }
  long dram(double clock_mhz) const {
    const double all = static_cast<double>(seq_bytes) / Mem::kEfficiency +
                       static_cast<double>(burst_bytes) / Mem::kGatherEfficiency;
    const double shared = all / Mem::kMemoryChannels;
    const double weighted = busiest > shared ? busiest : shared;
    return static_cast<long>(weighted / dram_bytes_per_clock<Mem>(clock_mhz, 1.0) + 0.999999);
  }

 private:
  void note_bundle(double weighted_bytes) {
    if (weighted_bytes > busiest) busiest = weighted_bytes;
  }
};

// Adds one phase (compute cycles and its traffic) to a step: the phase costs the max of its three terms.
template <class Mem>
inline void add_phase(StepCost& c, long compute, const PhaseTraffic<Mem>& t, double clock_mhz) {
  const StepRoofline r = {compute, t.port_words, t.dram(clock_mhz)};
  c.compute_cycles += r.compute_cycles;
  c.port_cycles += r.port_cycles;
  c.dram_cycles += r.dram_cycles;
  c.cycles += r.cycles();
  c.bytes += t.seq_bytes + t.burst_bytes;
}

// The size check that opens a packed top's call: one 32-bit count per item into an on-chip copy, Lat + 1 +
// (n - 1) clocks, 4 n bytes on a 32-bit bundle.
template <class Mem>
inline void add_count_check_phase(StepCost& c, long n, double clock_mhz) {
  PhaseTraffic<Mem> t;
  t.stream(4 * n, 32);
  add_phase(c, pipelined_loop_cycles(Mem::kAxiLatency + 1, 1, n), t, clock_mhz);
}

inline StepCost zero_cost() {
  StepCost c;
  c.compute_cycles = c.port_cycles = c.dram_cycles = c.cycles = c.bytes = c.bram18k = 0;
  return c;
}


// Depth of the cost's accumulation in the projection pass: the cost is summed in double (cost_sum.hpp),
// so a float datapath converts each term (one clock) and adds it in the double adder; the double datapath
// of the default table adds it in its own adder. Any other table is counted with the conversion.
template <class Fpu>
struct CostAccumulateDepth {
  static constexpr long value = Kintex7Fpu200<CostSum>::kAddLatency + 1;
};
template <>
struct CostAccumulateDepth<Kintex7Fpu200<CostSum>> {
  static constexpr long value = Kintex7Fpu200<CostSum>::kAddLatency;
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
                                      (Lm + La) + CostAccumulateDepth<Fpu>::value;
  // projection up to r, then dx/dp, D, -[q]x J_l, A = D (G J_l)
  static constexpr long kJacobian = (Lm + 3 * La) + Ld + Lm + (Lm + La) + 2 * (Lm + La) + (Lm + La + Lm) +
                                    (Lm + La) + (Lm + 2 * La) + (Lm + 2 * La);
  static constexpr long kGramTerm = Lm + La;  // M[r] M[c] + M[N+r] M[N+c]
  static constexpr long kW = Lm + La;
  static constexpr long kVInverse = (Lm + La) + (Lm + 2 * La) + Ld + Lm;  // cofactors, det, 1/det, scale
  // One damped diagonal entry (damped_diagonal): the clamp's two compares, mu times it, the add. Its
  // operators are the fabric's, whose latencies the FPU table's DSP48 ones stand for here: a depth, paid
  // once per call or per row, not per block.
  static constexpr long kDamp = 2 * Fpu::kCmpLatency + Lm + La;
  static constexpr long kY = Lm + 2 * La;
  static constexpr long kSTerm = Lm + 2 * La;          // 3-term product sum of a cell
  static constexpr long kRhsTerm = Lm + 2 * La;        // Y[r,:] . eps_b
  static constexpr long kBackSubTerm = Lm + kCnp * La;  // W^T delta_a: w_transpose_times' 9-add chains
  static constexpr long kBackSubSolve = La + Lm + 2 * La;  // eps_b - sum, V^-1 * rhs
};

// Trips of the packed point-group loop over points first .. end - 1 with L lanes: per group of L points,
// L times its longest list (at least 1).
inline long point_group_trips(int first, int end, const int* point_ptr, int L) {
  long trips = 0;
ModelPointGroupTrips:
  for (int g = first; g < end; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
    long longest = 1;
  ModelPointGroupLength:
    for (int i = g; i < g + L && i < end; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=8
      const long len = point_ptr[i + 1] - point_ptr[i];
      longest = len > longest ? len : longest;
    }
    trips += L * longest;
  }
  return trips;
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

// The calls a problem's S tiles are cut into (host/device/s_tile_top.hpp, plan_s_tile_calls: runs of
// records within the shipped top's maxima, a record a pair, or the part of one in a chunk of its row
// camera's observations): call c holds records first_record[c] .. first_record[c + 1] - 1; record r
// belongs to the call's local row record_row[r] (rows are loaded when it changes), has record_terms[r]
// terms, and its row holds row_obs[r] Y blocks. count 0: one call of every pair, every camera with
// observations a row once (a layout the host has not cut).
struct STileCalls {
  int count;
  const int* first_record;  // count + 1
  const int* record_row;
  const int* record_terms;
  const int* row_obs;
  // The top's on-chip buffers, fixed by its maxima whatever the problem: its Y row buffer's blocks
  // (MaxRowObs) and its pair records (MaxPairs); 0 = sized by the problem (no top priced).
  int max_row_obs;
  int max_pairs;
};

// Cost of the packed S-tile engine (s_tile_engine_packed) on a layout, as its loops run in each of the
// calls (Lat = the AXI latency Mem::kAxiLatency, W = STileWords<T>, lanes = lanes_at_ii<Fpu, TermII>):
//   size check   per call, one pair record per clock into the on-chip copy: Lat + 1 + (P_c - 1); 32 bytes
//                each (256-bit bundle)
//   per row j    (per call, each row camera of its pairs) U*_j load: Lat + 1 + (W::kTile - 1), 64 W::kTile bytes;
//                Y load: Lat + 1 + (n_j W::kBlock - 1), 64 n_j W::kBlock bytes (sequential bursts)
//   per pair     terms: (2 Lat + kSTerm) + II (t - 1) + La + reduction_depth(lanes) (index record, then
//                the W block it names, then the MAC; drain and lane tree), with 8t bytes of records (64-bit
//                bundle) and t gathers of 64 W::kBlock bytes (W blocks), II = TermII unless the
//                requests in flight bound it (axi_gather_ii, memory_model.hpp);
//                fold: (La + reduction_depth(lanes) + La) + (81 / FoldWidth - 1);
//                store: 1 + (W::kTile - 1), 64 W::kTile bytes
// Each of those loops is one phase (they run one after the other). On chip: the Y row buffer (MaxRowObs x
// 27 scalars in 27 banks) and the copy of the pair records (MaxPairs x 256 bits) at the top's maxima when
// the calls name them (else the problem's largest row and call), and the m_axi ports' buffers;
// accumulators, U*_j and the finished tile are registers.
template <class Fpu, int FoldWidth, int TermII, class Mem>
StepCost s_tile_engine_cost(int m, const int* cam_ptr, int num_pairs, const int* pair_ptr, long* compute_only,
                            const STileCalls& calls) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef STileWords<T> Wd;
  using Dp = SbaDepths<Fpu>;
  constexpr int lanes = lanes_at_ii<Fpu, TermII>();
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  long max_row = 0, max_call_pairs = 0;
  const long tail = Dp::La + FpuStructure<Fpu>::reduction_depth(lanes);
  // A row load: U_j, its 9 diagonal entries damped (STileDampU; every row is priced damped, a later
  // chunk's row, which skips it, included), then the row's Y blocks.
  const auto load_row = [&](long nj) {
    max_row = nj > max_row ? nj : max_row;
    PhaseTraffic<Mem> tu, ty;
    tu.stream(wbytes * Wd::kTile);
    add_phase(c, pipelined_loop_cycles(lat + 1, 1, Wd::kTile), tu, mhz);
    add_phase(c, pipelined_loop_cycles(Dp::kDamp, 1, kCnp), PhaseTraffic<Mem>(), mhz);
    ty.stream(wbytes * Wd::kBlock * nj);
    add_phase(c, pipelined_loop_cycles(lat + 1, 1, Wd::kBlock * nj), ty, mhz);
  };
  const auto size_check = [&](long pairs) {
    max_call_pairs = pairs > max_call_pairs ? pairs : max_call_pairs;
    PhaseTraffic<Mem> t;
    t.stream(32L * pairs, 256);
    add_phase(c, pipelined_loop_cycles(lat + 1, 1, pairs), t, mhz);
  };
  // A pair record of t terms: the term loop, the fold, the store.
  const auto tile = [&](long t) {
    PhaseTraffic<Mem> tt, ts;
    tt.stream(8 * t, 64);
    tt.gather(t, wbytes * Wd::kBlock);
    add_phase(c, t <= 0 ? 0 : pipelined_loop_cycles(2 * lat + Dp::kSTerm, axi_gather_ii<Mem>(TermII), t) + tail, tt,
              mhz);
    add_phase(c, pipelined_loop_cycles(tail + Dp::La, 1, kUBlock / FoldWidth), PhaseTraffic<Mem>(), mhz);
    ts.stream(wbytes * Wd::kTile);
    add_phase(c, pipelined_loop_cycles(1, 1, Wd::kTile), ts, mhz);
  };
  if (calls.count > 0) {
  ModelEngineCalls:
    for (int k = 0; k < calls.count; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=65536
      size_check(calls.first_record[k + 1] - calls.first_record[k]);
      int row = -1;
    ModelEngineCallRecords:
      for (int r = calls.first_record[k]; r < calls.first_record[k + 1]; ++r) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=2080
        if (calls.record_row[r] != row) {
          row = calls.record_row[r];
          load_row(calls.row_obs[r]);
        }
        tile(calls.record_terms[r]);
      }
    }
  } else {
    size_check(num_pairs);
  ModelEngineRows:
    for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=65536
      if (cam_ptr[j + 1] > cam_ptr[j]) load_row(cam_ptr[j + 1] - cam_ptr[j]);
    }
  ModelEnginePairs:
    for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=16777216
      tile(pair_ptr[p + 1] - pair_ptr[p]);
    }
  }
  // On chip: the Y row buffer, the pair records, and the buffers the S-tile tops' m_axi options imply
  // (hls/tops/templates/sba_stile.cpp.in): pairs, terms, U* and Y read 16 requests x 16 beats, W 64
  // requests x one block, S written 16 x 16.
  constexpr int kPairBits = 8 * static_cast<int>(sizeof(STilePair)), kTermBits = 8 * static_cast<int>(sizeof(STileTerm));
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  const long port_buffers = axi_port_buffer_bram18k(kRd, kBurst, kPairBits) +
                            axi_port_buffer_bram18k(kRd, kBurst, kTermBits) +
                            2 * axi_port_buffer_bram18k(kRd, kBurst, kWord) +
                            axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kBlock, kWord) +
                            axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord);
  if (calls.max_row_obs > 0) max_row = calls.max_row_obs;
  if (calls.max_pairs > 0) max_call_pairs = calls.max_pairs;
  c.bram18k = bram18k_blocks(max_row * kWBlock, 8 * static_cast<int>(sizeof(T)), kWBlock) +
              bram18k_blocks(max_call_pairs, kPairBits, 1) + port_buffers;
  if (compute_only) *compute_only = c.compute_cycles;
  return c;
}

// The fewest external-memory bytes any schedule of line 10 can move: a bound on every S-tile design, not on
// this engine alone. Y_ij and W_ij come from earlier steps (Y, the camera blocks) through DRAM, one block
// each per observation, and S = U* - sum Y W^T needs every one of them at least once; U*_j is needed once
// for each camera that has observations (it has the diagonal tile S_jj), and each tile S_jk, j <= k, is
// written once. In the tops' packing (STileWords<T>, words of Mem::kMaxAxiWordBits):
//   bound = word bytes x (2 W::kBlock nnz + W::kTile (cameras with observations + P)).
// The index data saying which blocks meet in which tile is left out (any design needs some), so it stays a
// bound. The shipped engine gathers W once per term, not once per observation: a point seen by k cameras
// has k observations but k(k+1)/2 terms, which is where its bytes exceed this (docs/vitis_handoff.md).
template <class T, class Mem = Kc705Memory>
long s_tile_dram_lower_bound(int m, const int* cam_ptr, int num_pairs) {
  typedef STileWords<T> Wd;
  long rows = 0;
BoundRows:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=65536
    rows += cam_ptr[j + 1] > cam_ptr[j] ? 1 : 0;
  }
  const long nnz = m > 0 ? cam_ptr[m] : 0;
  return Mem::kMaxAxiWordBits / 8L * (2L * Wd::kBlock * nnz + static_cast<long>(Wd::kTile) * (rows + num_pairs));
}

// Cost of the packed back substitution (back_substitution_packed) on a layout, cut into calls of the
// shipped tops' size as the host cuts it (call_run_end over point_ptr), as its loops run (Lat = Mem::kAxiLatency,
// W = BackSubWords<T>, L = back_sub_lanes, II = W::kTermII unless the requests in flight bound it):
//   per call     size check: one count per clock, Lat + 1 + (n_c - 1), 4 n_c bytes (32-bit bundle);
//                trips: (2 Lat + kBackSubTerm + La + kBackSubSolve) + II (trips - 1), trips = sum over the
//                call's groups of L K_g (K_g its longest list, at least 1), with 64 W::kPoint bytes in and
//                64 bytes out per point, 8 bytes of records per term (64-bit bundle) and per term two
//                gathers: 64 W::kBlock bytes of W and 64 W::kCamera of delta_a
// Each loop is one phase. On chip: the top's copies of MaxPoints counts and group lengths (its arrays are
// that size whatever a call holds) and the m_axi ports' buffers.
template <class Fpu, class Mem>
StepCost back_substitution_packed_cost(int n, const int* point_ptr) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef BackSubWords<T> Wd;
  using Dp = SbaDepths<Fpu>;
  constexpr int L = back_sub_lanes<T, Fpu>();
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  for_each_call_run(n, point_ptr, kPointRunPoints, kPointRunTerms, [&](int first, int end) {
    const long np = end - first, terms = point_ptr[end] - point_ptr[first];
    const long trips = point_group_trips(first, end, point_ptr, L);
    add_count_check_phase<Mem>(c, np, mhz);
    PhaseTraffic<Mem> tt;
    tt.stream(wbytes * Wd::kPoint * np), tt.stream(wbytes * Wd::kOut * np), tt.stream(8 * terms, 64);
    tt.gather(terms, wbytes * Wd::kBlock), tt.gather(terms, wbytes * Wd::kCamera);
    add_phase(c,
              pipelined_loop_cycles(2 * lat + Dp::kBackSubTerm + Dp::La + Dp::kBackSubSolve,
                                    axi_gather_ii<Mem>(Wd::kTermII), trips),
              tt, mhz);
  });
  // On chip: the counts and group lengths (MaxPoints), and the buffers the tops' m_axi options imply
  // (hls/tops/templates/sba_backsub.cpp.in): counts, point words and records read 16 requests x 16
  // beats, W and delta_a 64 requests x one block, delta_b written 16 x 16.
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  const long port_buffers = axi_port_buffer_bram18k(kRd, kBurst, 32) + axi_port_buffer_bram18k(kRd, kBurst, kWord) +
                            axi_port_buffer_bram18k(kRd, kBurst, 64) +
                            axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kBlock, kWord) +
                            axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kCamera, kWord) +
                            axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord);
  c.bram18k = bram18k_blocks(kPointRunPoints, 32, 1) + bram18k_blocks((kPointRunPoints + L - 1) / L, 32, 1) +
              port_buffers;
  return c;
}

// Cost of the packed inverses (v_inverse_packed): runs of kVInverseTopPoints points as the host cuts them, per
// call of n_c points (Lat + kDamp + kVInverse) + II (n_c - 1) (W = VInverseWords<T>, II = W::kII: the damping
// shares the loop), with 64 W::kBlock n_c bytes of V in and of V*^-1 out. On chip: the m_axi ports' buffers
// only.
template <class Fpu, class Mem>
StepCost v_inverse_packed_cost(int n) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef VInverseWords<T> Wd;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
ModelVInverseCalls:
  for (int first = 0; first < n; first += kVInverseTopPoints) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=64
    const long np = n - first < kVInverseTopPoints ? n - first : kVInverseTopPoints;
    PhaseTraffic<Mem> t;
    t.stream(wbytes * Wd::kBlock * np), t.stream(wbytes * Wd::kBlock * np);
    add_phase(c, pipelined_loop_cycles(Mem::kAxiLatency + SbaDepths<Fpu>::kDamp + SbaDepths<Fpu>::kVInverse, Wd::kII, np),
              t, mhz);
  }
  // The buffers the tops' m_axi options imply (hls/tops/templates/sba_vinv.cpp.in): V* read 16 requests x
  // 16 beats, V*^-1 written 16 x 16.
  c.bram18k = axi_port_buffer_bram18k(Mem::kAxiReadOutstanding, Mem::kAxiReadBurst, Mem::kMaxAxiWordBits) +
              axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, Mem::kMaxAxiWordBits);
  return c;
}

// DSP48 of the packed inverses: invert_spd3's 30 multipliers and 11 adders (its divider takes no DSP48 by
// the FPU table) shared W::kII ways (an estimate, not a synthesis result).
template <class Fpu>
constexpr int v_inverse_dsp() {
  typedef typename FpuScalar<Fpu>::type T;
  return (30 * Fpu::kMulDsp + 11 * Fpu::kAddDsp + VInverseWords<T>::kII - 1) / VInverseWords<T>::kII;
}

// Cost of the packed Y blocks (y_blocks_packed) on a layout, in the camera runs of the right-hand side's
// calls (call_run_end over cam_ptr), as its loop runs (Lat = Mem::kAxiLatency, W = YWords<T>, II = W::kII
// unless the requests in flight bound it): per call of n_c observations, (2 Lat + kY) + II (n_c - 1), with
// 4 n_c bytes of point indices (32-bit bundle), 64 W::kBlock n_c bytes of W in and of Y out, and n_c
// gathers of 64 W::kVinv bytes of V*^-1. On chip: the m_axi ports' buffers only.
template <class Fpu, class Mem>
StepCost y_blocks_packed_cost(int m, const int* cam_ptr) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef YWords<T> Wd;
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  for_each_call_run(m, cam_ptr, kCameraRunCameras, kCameraRunObs, [&](int first, int end) {
    const long n = cam_ptr[end] - cam_ptr[first];
    PhaseTraffic<Mem> t;
    t.stream(4 * n, 32), t.stream(wbytes * Wd::kBlock * n), t.stream(wbytes * Wd::kBlock * n);
    t.gather(n, wbytes * Wd::kVinv);
    add_phase(c, pipelined_loop_cycles(2 * lat + SbaDepths<Fpu>::kY, axi_gather_ii<Mem>(Wd::kII), n), t, mhz);
  });
  // The buffers the tops' m_axi options imply (hls/tops/templates/sba_yblocks.cpp.in): point indices and W
  // read 16 requests x 16 beats, V*^-1 64 requests x one block, Y written 16 x 16.
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  c.bram18k = axi_port_buffer_bram18k(kRd, kBurst, 32) + axi_port_buffer_bram18k(kRd, kBurst, kWord) +
              axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kVinv, kWord) +
              axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord);
  return c;
}

// DSP48 of the packed Y blocks: 81 multipliers and 54 adders (27 three-term products) shared W::kII ways (an
// estimate, not a synthesis result).
template <class Fpu>
constexpr int y_blocks_dsp() {
  typedef typename FpuScalar<Fpu>::type T;
  return (81 * Fpu::kMulDsp + 54 * Fpu::kAddDsp + YWords<T>::kII - 1) / YWords<T>::kII;
}

// Cost of the packed point blocks (point_blocks_packed) on a layout, cut into the point runs of the shipped
// tops' calls (call_run_end over point_ptr), as its loops run (Lat = Mem::kAxiLatency, W = PointBlocksWords<T>,
// L = point_block_lanes, II = W::kTermII unless the requests in flight bound it):
//   per call     size check: one count per clock, Lat + 1 + (n_c - 1), 4 n_c bytes (32-bit bundle);
//                trips: (2 Lat + La) + II (trips - 1), point_group_trips of the call, with 4 bytes of records
//                per term (32-bit bundle), a gather of 64 W::kTerm bytes per term, and 64 (W::kV + 1)
//                bytes out per point
// Each loop is one phase. On chip: the top's copies of MaxPoints counts and group lengths (its arrays are
// that size whatever a call holds) and the m_axi ports' buffers.
template <class Fpu, class Mem>
StepCost point_blocks_packed_cost(int n, const int* point_ptr) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef PointBlocksWords<T> Wd;
  constexpr int L = point_block_lanes<T, Fpu>();
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  for_each_call_run(n, point_ptr, kPointRunPoints, kPointRunTerms, [&](int first, int end) {
    const long np = end - first, terms = point_ptr[end] - point_ptr[first];
    add_count_check_phase<Mem>(c, np, mhz);
    PhaseTraffic<Mem> tt;
    tt.stream(4 * terms, 32), tt.stream(wbytes * Wd::kV * np), tt.stream(wbytes * Wd::kOut * np);
    tt.gather(terms, wbytes * Wd::kTerm);
    add_phase(c,
              pipelined_loop_cycles(2 * lat + Fpu::kAddLatency, axi_gather_ii<Mem>(Wd::kTermII),
                                    point_group_trips(first, end, point_ptr, L)),
              tt, mhz);
  });
  // On chip: the counts and group lengths (MaxPoints), and the buffers the tops' m_axi options imply
  // (hls/tops/templates/sba_ptblocks.cpp.in): counts and records read 16 requests x 16 beats, point terms
  // 64 requests x one term, V and eps_b written 16 x 16.
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  const long port_buffers = 2 * axi_port_buffer_bram18k(kRd, kBurst, 32) +
                            axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kTerm, kWord) +
                            2 * axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord);
  c.bram18k = bram18k_blocks(kPointRunPoints, 32, 1) + bram18k_blocks((kPointRunPoints + L - 1) / L, 32, 1) +
              port_buffers;
  return c;
}

// DSP48 of the packed point blocks: the trip loop's 9 lane adders (its terms come multiplied from the camera
// blocks) shared W::kTermII ways (an estimate, not a synthesis result).
template <class Fpu>
constexpr int point_blocks_dsp() {
  typedef typename FpuScalar<Fpu>::type T;
  return (kPointTermScalars * Fpu::kAddDsp + PointBlocksWords<T>::kTermII - 1) / PointBlocksWords<T>::kTermII;
}

// Cost of the packed evaluation and linearisation (jacobian_records_packed) as its top runs it, cut into the
// camera runs of the shipped tops' calls: per call the count check; per camera its parameters' words (Lat + 1
// + (W::kCamera - 1)) and the prologue (R and J_l, kCameraPrologue), then the observation loop at II =
// term_ii, each trip reading the point index and the measurement in order, gathering the point's word (the
// gather waits one latency more: 2 Lat in the depth) and writing the record; the loop's depth is the
// Jacobian's (kJacobian) and the weight after it (|eps|^2, rho' by a division, its square root and the
// product), the cost term beside it (rho: a product and a logarithm, in LUTs as the divisions) and the double
// adder of the cost; per call the cost's one word out.
template <class Fpu, class Mem>
StepCost jacobian_packed_cost(int m, const int* cam_ptr,
                              int term_ii = JacobianWords<typename FpuScalar<Fpu>::type>::kPacedII) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef JacobianWords<T> Wd;
  using Dp = SbaDepths<Fpu>;
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  constexpr long meas = static_cast<long>(sizeof(ObservedPoint<T>));
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  for_each_call_run(m, cam_ptr, kCameraRunCameras, kCameraRunObs, [&](int first, int end) {
    add_count_check_phase<Mem>(c, end - first, mhz);
  ModelJacobianCameras:
    for (int j = first; j < end; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
      const long nj = cam_ptr[j + 1] - cam_ptr[j];
      PhaseTraffic<Mem> tc, to;
      tc.stream(wbytes * Wd::kCamera);
      add_phase(c, pipelined_loop_cycles(lat + 1, 1, Wd::kCamera) + Dp::kCameraPrologue, tc, mhz);
      to.stream(4 * nj, 32), to.stream(meas * nj, Wd::kMeasuredBits), to.stream(wbytes * Wd::kRecord * nj);
      to.gather(nj, wbytes * Wd::kPoint);
      const long depth = 2 * lat + Dp::kJacobian + (Dp::Lm + Dp::La) + Dp::Ld + Dp::Ls + Dp::Lm +
                         Kintex7Fpu200<CostSum>::kAddLatency;
      add_phase(c, pipelined_loop_cycles(depth, axi_gather_ii<Mem>(term_ii), nj), to, mhz);
    }
    PhaseTraffic<Mem> tcost;
    tcost.stream(static_cast<long>(sizeof(CostSum)), 64);
    add_phase(c, pipelined_loop_cycles(lat + 1, 1, 1), tcost, mhz);
  });
  // On chip: the counts (MaxCameras), and the buffers the tops' m_axi options imply (hls/tops/templates/
  // sba_jacobian.cpp.in): counts, point indices, cameras and measurements read 16 requests x 16 beats, the
  // points 64 requests x one word, the records and the cost written 16 x 16.
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  c.bram18k = bram18k_blocks(kCameraRunCameras, 32, 1) + 2 * axi_port_buffer_bram18k(kRd, kBurst, 32) +
              axi_port_buffer_bram18k(kRd, kBurst, kWord) + axi_port_buffer_bram18k(kRd, kBurst, Wd::kMeasuredBits) +
              axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kPoint, kWord) +
              axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord) +
              axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, 64);
  return c;
}

// DSP48 of the packed evaluation and linearisation, counted from jacobian_record's code and the loop's cost
// term: the projection (18 multipliers, 12 adders), dx/dp (12, 3), D (10, 2), G J_l (27, 18), A's rotation
// and B's rows (36, 24), the distortion columns (11), the error (2 adders), |eps|^2 (2, 1), the weights of both
// losses (Huber c^2; Cauchy c^2 and 1 + s / c^2: 2, 1), the record times sqrt(rho') (26) and rho of both
// losses (Huber 2 c sqrt(s) - c^2; Cauchy c^2 log1p(s / c^2): 3, 1): 147 multipliers and 64 adders in T and
// the cost's double adder, shared term_ii ways; divisions, square roots and the logarithm are in LUTs
// (kDivDsp, kSqrtDsp), and the camera prologue, which is not pipelined, is counted as one multiplier and one
// adder that its operations share (an estimate, not a synthesis result).
template <class Fpu>
constexpr int jacobian_dsp(int term_ii = JacobianWords<typename FpuScalar<Fpu>::type>::kPacedII) {
  return (147 * Fpu::kMulDsp + 64 * Fpu::kAddDsp + Kintex7Fpu200<CostSum>::kAddDsp + term_ii - 1) / term_ii +
         Fpu::kMulDsp + Fpu::kAddDsp;
}

// Cost of the packed camera blocks (camera_blocks_packed) on a layout, cut into the camera runs of the
// shipped tops' calls (call_run_end over cam_ptr), as its loops run (Lat = Mem::kAxiLatency,
// W = CameraBlocksWords<T>, L = FpuStructure lanes, II = W::kTermII):
//   per call     size check: one count per clock, Lat + 1 + (m_c - 1), 4 m_c bytes (32-bit bundle)
//   per camera   observations: (Lat + kGramTerm + La) + II (n_j - 1), with 64 W::kRecord n_j bytes of
//                records in and 64 (W::kBlock + W::kPointTerm) n_j bytes of W and point terms out (its
//                records are read in order: no address waits on data, one latency ahead);
//                fold: reduction_depth(L) + (54 - 1), the 54 sums one per clock;
//                stores: W::kTile + W::kCamera words at one per clock (depth 1), U and eps_a out
// Each loop is one phase. On chip: the top's copy of MaxCameras counts (its array is that size whatever a
// call holds) and the m_axi ports' buffers (lanes are registers).
template <class Fpu, class Mem>
StepCost camera_blocks_packed_cost(int m, const int* cam_ptr) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef CameraBlocksWords<T> Wd;
  using Dp = SbaDepths<Fpu>;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  for_each_call_run(m, cam_ptr, kCameraRunCameras, kCameraRunObs, [&](int first, int end) {
    add_count_check_phase<Mem>(c, end - first, mhz);
  ModelCameraBlocksCameras:
    for (int j = first; j < end; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
      const long nj = cam_ptr[j + 1] - cam_ptr[j];
      PhaseTraffic<Mem> to, tf, ts;
      to.stream(wbytes * Wd::kRecord * nj), to.stream(wbytes * Wd::kBlock * nj), to.stream(wbytes * Wd::kPointTerm * nj);
      add_phase(c, pipelined_loop_cycles(lat + Dp::kGramTerm + Dp::La, Wd::kTermII, nj), to, mhz);
      add_phase(c, pipelined_loop_cycles(FpuStructure<Fpu>::reduction_depth(L), 1, kCameraSums), tf, mhz);
      ts.stream(wbytes * Wd::kTile), ts.stream(wbytes * Wd::kCamera);
      add_phase(c, pipelined_loop_cycles(1, 1, Wd::kTile) + pipelined_loop_cycles(1, 1, Wd::kCamera), ts, mhz);
    }
  });
  // On chip: the counts (MaxCameras), and the buffers the tops' m_axi options imply (hls/tops/templates/
  // sba_camblocks.cpp.in): counts and records read 16 requests x 16 beats, W, the point terms, U and eps_a
  // written 16 x 16.
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  const long port_buffers = axi_port_buffer_bram18k(kRd, kBurst, 32) + axi_port_buffer_bram18k(kRd, kBurst, kWord) +
                            4 * axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord);
  c.bram18k = bram18k_blocks(kCameraRunCameras, 32, 1) + port_buffers;
  return c;
}

// DSP48 of the packed camera blocks: the observation loop's 180 multipliers and 144 adders (W 54 + 27, U's
// upper triangle 90 + 45, A^T eps 18 + 9, the point terms 18 + 9, the 54 lane adds) shared W::kTermII
// ways, and the fold's one adder tree of L - 1 adders (an estimate, not a synthesis result).
template <class Fpu>
constexpr int camera_blocks_dsp() {
  typedef typename FpuScalar<Fpu>::type T;
  typedef CameraBlocksWords<T> Wd;
  return (180 * Fpu::kMulDsp + 144 * Fpu::kAddDsp + Wd::kTermII - 1) / Wd::kTermII +
         (FpuStructure<Fpu>::kAccumulatorLanes - 1) * Fpu::kAddDsp;
}

// Cost of the packed right-hand side (reduced_rhs_packed) on a layout, cut into calls of the shipped tops'
// size as the host cuts it (call_run_end over cam_ptr), as its loops run (Lat = Mem::kAxiLatency,
// W = ERhsWords<T>, L = FpuStructure lanes, II = W::kTermII unless the requests in flight bound it):
//   per call     size check: one count per clock, Lat + 1 + (m_c - 1), 4 m_c bytes (32-bit bundle)
//   per camera   observations: (2 Lat + kRhsTerm + La) + II (n_j - 1), with 4 n_j bytes of point indices
//                (32-bit bundle), 64 W::kBlock n_j bytes of Y and n_j gathers of one eps_b word;
//                store: (Lat + reduction_depth(L) + La) + W::kStoreII (W::kCamera - 1), eps_a in and e
//                out, 64 W::kCamera bytes each
// Each loop is one phase. On chip: the top's copy of MaxCameras counts (its array is that size whatever a
// call holds) and the m_axi ports' buffers (lanes are registers).
template <class Fpu, class Mem>
StepCost reduced_rhs_packed_cost(int m, const int* cam_ptr) {
  typedef typename FpuScalar<Fpu>::type T;
  typedef ERhsWords<T> Wd;
  using Dp = SbaDepths<Fpu>;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr long lat = Mem::kAxiLatency;
  constexpr long wbytes = Mem::kMaxAxiWordBits / 8;
  const double mhz = Fpu::kClockMHz;
  StepCost c = zero_cost();
  for_each_call_run(m, cam_ptr, kCameraRunCameras, kCameraRunObs, [&](int first, int end) {
    add_count_check_phase<Mem>(c, end - first, mhz);
  ModelERhsCameras:
    for (int j = first; j < end; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
      const long nj = cam_ptr[j + 1] - cam_ptr[j];
      PhaseTraffic<Mem> to, ts;
      to.stream(4 * nj, 32), to.stream(wbytes * Wd::kBlock * nj);
      to.gather(nj, wbytes * Wd::kPoint);
      add_phase(c, pipelined_loop_cycles(2 * lat + Dp::kRhsTerm + Dp::La, axi_gather_ii<Mem>(Wd::kTermII), nj), to,
                mhz);
      ts.stream(wbytes * Wd::kCamera), ts.stream(wbytes * Wd::kCamera);
      add_phase(c,
                pipelined_loop_cycles(lat + FpuStructure<Fpu>::reduction_depth(L) + Dp::La, Wd::kStoreII, Wd::kCamera),
                ts, mhz);
    }
  });
  // On chip: the counts (MaxCameras), and the buffers the tops' m_axi options imply (hls/tops/templates/
  // sba_erhs.cpp.in): counts, point indices, Y and eps_a read 16 requests x 16 beats, eps_b 64 requests x
  // one word, e written 16 x 16.
  constexpr int kRd = Mem::kAxiReadOutstanding, kBurst = Mem::kAxiReadBurst, kWord = Mem::kMaxAxiWordBits;
  const long port_buffers = 2 * axi_port_buffer_bram18k(kRd, kBurst, 32) +
                            2 * axi_port_buffer_bram18k(kRd, kBurst, kWord) +
                            axi_port_buffer_bram18k(Mem::kAxiGatherOutstanding, Wd::kPoint, kWord) +
                            axi_port_buffer_bram18k(Mem::kAxiWriteOutstanding, Mem::kAxiWriteBurst, kWord);
  c.bram18k = bram18k_blocks(kCameraRunCameras, 32, 1) + port_buffers;
  return c;
}

// DSP48 of the packed right-hand side: the observation loop's 27 multipliers and 27 adders (Y eps_b, the
// lane adds) shared W::kTermII ways, and the store's min(9, lanes) entries of L - 1 tree adders and a
// subtraction each, shared W::kStoreII ways (an estimate, not a synthesis result).
template <class Fpu>
constexpr int e_rhs_dsp() {
  typedef typename FpuScalar<Fpu>::type T;
  typedef ERhsWords<T> Wd;
  return (27 * (Fpu::kMulDsp + Fpu::kAddDsp) + Wd::kTermII - 1) / Wd::kTermII +
         (Wd::kStoreII * FpuStructure<Fpu>::kAccumulatorLanes * Fpu::kAddDsp + Wd::kStoreII - 1) / Wd::kStoreII;
}

// DSP48 of the packed back substitution: its one pipelined body holds 36 multipliers (W^T delta_a 27, the
// point's V*^-1 rhs 9) and 39 adders (27 in the column chains, 3 lane adds, 3 subtractions, 6 in the 3x3
// product), shared II = BackSubWords<T>::kTermII ways by the scheduler (an estimate, not a synthesis result).
template <class Fpu>
constexpr int back_sub_dsp() {
  typedef typename FpuScalar<Fpu>::type T;
  return (36 * Fpu::kMulDsp + 39 * Fpu::kAddDsp + BackSubWords<T>::kTermII - 1) / BackSubWords<T>::kTermII;
}

// DSP48 of the shipped SBA tops beside the S-tile engine and the linearisation (camera and point blocks, V*^-1, Y,
// e, delta_b), whose variants the hardware model chooses together (host/ba/hw_model.cpp): one design
// holds them all at once (one xclbin, one block design), so the engine's variant gets the part's budget
// less this.
template <class Fpu>
constexpr int tops_beside_engine_dsp() {
  return camera_blocks_dsp<Fpu>() + point_blocks_dsp<Fpu>() + v_inverse_dsp<Fpu>() + y_blocks_dsp<Fpu>() +
         e_rhs_dsp<Fpu>() + back_sub_dsp<Fpu>();
}

// DSP48E1 slices of the seed's board part, the budget the engine variant and the tops beside it share.
constexpr int kKc705Dsp = Kc705Memory::kDsp48Slices;

// Multipliers of the S-tile engine's 9x9x3 MAC array shared TermII ways (243 / TermII), and its DSP48:
// as many multipliers and adders (81 cells x (2 adders of the 3-term tree + 1 accumulator adder), shared
// TermII ways), and FoldWidth fold trees of lanes - 1 adders plus a U* subtractor each.
template <int TermII>
constexpr int s_tile_mac_units() {
  return (kUBlock * kPnp + TermII - 1) / TermII;
}
template <class Fpu, int FoldWidth, int TermII>
constexpr int s_tile_engine_dsp() {
  return s_tile_mac_units<TermII>() * (Fpu::kMulDsp + Fpu::kAddDsp) +
         FoldWidth * lanes_at_ii<Fpu, TermII>() * Fpu::kAddDsp;
}

// One LM iteration (the full Algorithm 1 pass) on a problem with the given layout arrays; the S tiles in
// the calls s_tile_calls describes (default: one call of every pair).
template <class Fpu, int FoldWidth = kSTileFoldWidth, int TermII = 1, class Mem = Kc705Memory>
SbaCycleReport sba_iteration_cycles(int m, int n, const int* cam_ptr, const int* point_ptr, int num_pairs,
                                    const int* pair_ptr,
                                    const STileCalls& s_tile_calls = STileCalls{0, nullptr, nullptr, nullptr, nullptr, 0, 0}) {
  typedef typename FpuScalar<Fpu>::type T;
  using Dp = SbaDepths<Fpu>;
  const long s = static_cast<long>(sizeof(T));
  const double mhz = Fpu::kClockMHz;
  SbaCycleReport rep;
  rep.steps.clear();
  const long nnz = cam_ptr[m];
  long proj = 0;
ModelCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=65536
    const long nj = cam_ptr[j + 1] - cam_ptr[j];
    proj += Dp::kCameraPrologue + pipelined_loop_cycles(Dp::kProjection, 1, nj);
  }
  long terms = 0;
ModelTerms:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=16777216
    terms += pair_ptr[p + 1] - pair_ptr[p];
  }
  const long mi = 4L * (m + 1), oi = 4L * nnz;  // index arrays
ModelInitSteps:
  for (int k = 0; k < kSbaSteps; ++k) {
    rep.cost[k] = zero_cost();
    rep.name[k] = sba_step_name(k);
  }
  {  // projection_error
    PhaseTraffic<Mem> t;
    t.stream(9 * m * s), t.stream(mi), t.stream(oi), t.stream(2 * nnz * s), t.stream(2 * nnz * s);
    t.gather(nnz, 3 * s);
    add_phase(rep.cost[kStepProjection], proj, t, mhz);
  }
  rep.cost[kStepJacobian] = jacobian_packed_cost<Fpu, Mem>(m, cam_ptr);
  rep.cost[kStepCameraBlocks] = camera_blocks_packed_cost<Fpu, Mem>(m, cam_ptr);
  rep.cost[kStepPointBlocks] = point_blocks_packed_cost<Fpu, Mem>(n, point_ptr);
  // augment: no pass of its own (the inverses damp V, the S-tile engine U, priced in their steps).
  rep.cost[kStepAugment] = zero_cost();
  rep.cost[kStepVInverse] = v_inverse_packed_cost<Fpu, Mem>(n);
  rep.cost[kStepY] = y_blocks_packed_cost<Fpu, Mem>(m, cam_ptr);
  rep.engine_cycles = 0;
  rep.cost[kStepSTiles] =
      s_tile_engine_cost<Fpu, FoldWidth, TermII, Mem>(m, cam_ptr, num_pairs, pair_ptr, &rep.engine_cycles, s_tile_calls);
  rep.cost[kStepReducedRhs] = reduced_rhs_packed_cost<Fpu, Mem>(m, cam_ptr);
  {  // s_solve (dense Cholesky; replace_step puts the solve the run used in its place)
    PhaseTraffic<Mem> t;
    const long dim = static_cast<long>(kCnp) * m;
    t.stream(81L * num_pairs * s), t.stream(9 * m * s), t.stream(9 * m * s);
    add_phase(rep.cost[kStepSSolve], s_solve_cycles<Fpu>(kCnp * m), t, mhz);
    rep.cost[kStepSSolve].bram18k = bram18k_blocks(dim * dim, 8 * static_cast<int>(s), kSSolveRowUnroll + 1);
  }
  rep.cost[kStepBackSubstitution] = back_substitution_packed_cost<Fpu, Mem>(n, point_ptr);
  rep.bram18k_design = 0;
ModelCollectSteps:
  for (int k = 0; k < kSbaSteps; ++k) {
    rep.steps.cycles[k] = rep.cost[k].cycles;
    rep.bram18k_design += rep.cost[k].bram18k;
  }
  const long engine = rep.steps.cycles[kStepSTiles];
  rep.mac_units = s_tile_mac_units<TermII>();
  rep.useful_macs = terms * kUBlock * kPnp;
  rep.mac_utilisation =
      engine > 0 ? static_cast<double>(rep.useful_macs) / (static_cast<double>(rep.mac_units) * engine) : 0.0;
  rep.engine_dsp = s_tile_engine_dsp<Fpu, FoldWidth, TermII>();
  return rep;
}

}  // namespace sba
}  // namespace lmhls
