// Cycle, DSP and memory model of the PCG reduced solve (pcg_solve.hpp), per CG iteration and per solve.
//
// Datapath: one "row unit" does every multiply of the solve: 18 multipliers (two 9-wide rows) and their
// adders. Its schedule follows the kernel's pipelined loops:
//   tile product (TileProductRows)   one tile row per clock: 9 multipliers + a 9-input adder tree for
//                                    S[r,:] . p_k, 9 multipliers + 9 lane accumulators for S[r,:] p_j[r];
//                                    a tile takes 9 clocks, the fold of its column lanes (TileProductFold)
//                                    overlaps the next tile (La - 1 extra adders);
//   preconditioner (PrecondRows)     one row of a 9x9 Schur-Jacobi block per clock (9 multipliers, tree);
//   vector passes                    9 words per clock (the vectors are partitioned cyclically by 9): p.q;
//                                    x += alpha p, r -= alpha q and r.r (3 products per word: 2 clocks per
//                                    9 words on 18 multipliers); r.z (fused with the preconditioner on the
//                                    second row of multipliers); p = z + beta p; the model value
//                                    Q = -x.(e + r) / 2 as two dot products x.e and x.r (1 clock per 9
//                                    words each); each dot product ends with an L-lane fold, alpha and beta
//                                    cost a divide, |r| a square root;
//   residual replacement             every kPcgResidualResetPeriod iterations one more product, of x
//                                    (read from DDR), and r = e - q (1 clock per 9 words);
//   Schur-Jacobi set-up (per solve)  each 9x9 inverse (invert_spd: 9^3/6 multiply-adds for the Cholesky
//                                    factor, 9 forward and 9 backward substitutions, ~2 9^3/3) on the row
//                                    unit's 9-wide rows: ceil(kInverseMacs / 9) clocks per camera plus 9
//                                    square roots and divides in its critical path. A tile whose
//                                    Cholesky fails (invert_preconditioner_block) takes 9 more divides,
//                                    one divide latency unrolled: not priced (data-dependent, at most
//                                    Ld per such camera, and float's failures are at small damping only).
// Memory (hls/fpu/memory_model.hpp): every phase is a StepRoofline, max(compute, busiest 512-bit bundle,
// all bytes at the part's sustained DRAM rate). The S tiles (81 words per pair) and the Schur-Jacobi
// blocks (81 per camera) are read once per CG iteration: from on-chip BRAM when they fit the PCG's BRAM
// budget (then they move no external bytes), else from DDR. The three 9m-word work vectors r, p and q (z
// shares q, as in the kernel) are on chip when they fit; otherwise every vector pass and the product's p/q
// accesses go to DDR as well. delta_a (x) streams from and to DDR in the update pass (2 x 9m words).
// The solve = set-up + iterations x per-iteration + iterations / kPcgResidualResetPeriod replacements, with
// the iteration count the run measured (a mean over steps: the replacements of one solve are
// floor(iterations / 10), so the mean over-counts by less than one replacement per solve).
//
// Sharing. During the solve the S-tile engine is idle; its array has 243 / TermII multipliers and as many
// adders (>= 27 and 27 for TermII <= 9), so the row unit can be the engine's array behind 2:1 operand
// multiplexers: 0 extra DSP48, 36 multiplexed operand pairs (LUTs, not modeled). A dedicated row unit costs
// dsp_dedicated below. Both are reported; the modeled cycles are the same.
#pragma once

#include "hls/fpu/cycle_model.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/pcg_solve_packed.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

constexpr int kPcgRowMultipliers = 2 * kCnp;          // 18
constexpr int kPcgAxiBits = 512;                      // bundle width of the S and block streams
constexpr long kPcgInverseMacs = 9 * 9 * 9 / 6 + 2 * 9 * 9 * 9 / 3;  // Cholesky + 2 x 9 substitutions
constexpr double kPcgBramShare = 0.5;  // share of the part's BRAM the solve may use when nothing else is known

struct PcgCycleReport {
  StepRoofline product;       // q = S p
  StepRoofline precondition;  // z = M^-1 r (+ r.z)
  StepRoofline vectors;       // p.q, x/r update + r.r, p update, divides and square root
  StepRoofline setup;         // per solve: Schur-Jacobi inverses, r = e, z, p, delta_a out
  StepRoofline reset;         // one residual replacement: q = S x, r = e - q
  long iteration_cycles;      // product + precondition + vectors
  bool s_on_chip, blocks_on_chip, vectors_on_chip;
  long bram18k;               // BRAM18 blocks of what is on chip
  long uram;                  // URAM blocks of what is on chip (the shipped top's vectors)
  bool shipped_top;           // priced as the shipped top's loops (pcg_top_cycles), not the shared datapath
  int dsp_dedicated;          // DSP48 of a dedicated row unit (18 multipliers, 18 + L adders)
  int dsp_shared_extra;       // 0: the row unit is the idle S-tile engine's array
  long solve_cycles(double iterations) const {
    const double per_iteration = static_cast<double>(iteration_cycles) +
                                 static_cast<double>(reset.cycles()) / kPcgResidualResetPeriod;
    return setup.cycles() + static_cast<long>(iterations * per_iteration + 0.5);
  }
};

// @tparam T    word type (float or double): sizes the bytes and the BRAM words
// @param m, num_pairs  cameras and S tiles
// @param bram_budget   BRAM18K the solve may fill (what the design's other buffers leave of the part);
//                      negative: kPcgBramShare of the part
template <class T, class Fpu = Kintex7Fpu200<T>, class Mem = Kc705Memory>
PcgCycleReport pcg_cycles(int m, int num_pairs, long bram_budget = -1) {
  constexpr long w = sizeof(T);
  constexpr int bits = 8 * sizeof(T);
  constexpr long La = Fpu::kAddLatency, Lm = Fpu::kMulLatency, Ld = Fpu::kDivLatency, Ls = Fpu::kSqrtLatency;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr long kTree9 = 4 * La;  // ceil(log2 9) adder levels
  constexpr long kFold = La + FpuStructure<Fpu>::reduction_depth(L);
  const double f = Fpu::kClockMHz;
  const long dim = static_cast<long>(kCnp) * m;
  const long pairs = num_pairs;
  PcgCycleReport rep;

  // What goes on chip, in order of use per clock: vectors, then S, then the blocks.
  const long budget = bram_budget >= 0 ? bram_budget : static_cast<long>(kPcgBramShare * Mem::kBram18kBlocks);
  const long vec_blocks = 3 * bram18k_blocks(dim, bits, kCnp);
  const long s_blocks = bram18k_blocks(pairs * kUBlock, bits, kCnp);
  const long m_blocks = bram18k_blocks(static_cast<long>(m) * kUBlock, bits, kCnp);
  rep.vectors_on_chip = vec_blocks <= budget;
  rep.s_on_chip = rep.vectors_on_chip && vec_blocks + s_blocks <= budget;
  rep.blocks_on_chip = rep.vectors_on_chip && vec_blocks + (rep.s_on_chip ? s_blocks : 0) + m_blocks <= budget;
  rep.bram18k = (rep.vectors_on_chip ? vec_blocks : 0) + (rep.s_on_chip ? s_blocks : 0) +
                (rep.blocks_on_chip ? m_blocks : 0);

  // Product: 9 clocks per tile; pair indices (2 ints) always stream; p_j, p_k read and q_j, q_k
  // read-modified-written per tile when the vectors are off chip.
  const long vec_off = rep.vectors_on_chip ? 0 : 1;
  const long product_bytes = pairs * 8 + (rep.s_on_chip ? 0 : pairs * kUBlock * w) +
                             vec_off * (pairs * 6 * kCnp * w + 2 * dim * w);
  rep.product.compute_cycles = pipelined_loop_cycles(Lm + kTree9 + La, 1, kCnp * pairs) + kFold + m;
  rep.product.port_cycles = port_cycles(product_bytes, kPcgAxiBits);
  rep.product.dram_cycles = dram_cycles<Mem>(product_bytes, f);

  // Preconditioner (+ r.z): one block row per clock.
  const long pre_bytes = (rep.blocks_on_chip ? 0 : static_cast<long>(m) * kUBlock * w) + vec_off * 2 * dim * w;
  rep.precondition.compute_cycles = pipelined_loop_cycles(Lm + kTree9, 1, dim) + Lm + La + kFold;
  rep.precondition.port_cycles = port_cycles(pre_bytes, kPcgAxiBits);
  rep.precondition.dram_cycles = dram_cycles<Mem>(pre_bytes, f);

  // Vector passes, 9 words per clock: p.q (1 clock per 9 words), update + r.r (2), x.e and x.r (1 each),
  // p update (1).
  const long per9 = ceil_div(dim, kCnp);
  const long dot9 = pipelined_loop_cycles(Lm + kTree9 + La, 1, per9) + kFold;
  // x read and written in the update and read twice for Q, e read for Q; off chip also p, q (p.q), r, q, r
  // (update), r (x.r), z, p, p (p update).
  const long vec_bytes = 5 * dim * w + vec_off * (2 * dim + 3 * dim + dim + 3 * dim) * w;
  rep.vectors.compute_cycles = dot9 + Ld                                                     // p.q, alpha
                               + pipelined_loop_cycles(Lm + La, 2, per9) + kFold + Ls + Ld   // update, |r|
                               + 2 * dot9                                                    // x.e, x.r
                               + Ld                                                          // beta
                               + pipelined_loop_cycles(Lm + La, 1, per9);                    // p update
  rep.vectors.port_cycles = port_cycles(vec_bytes, kPcgAxiBits);
  rep.vectors.dram_cycles = dram_cycles<Mem>(vec_bytes, f);

  rep.iteration_cycles = rep.product.cycles() + rep.precondition.cycles() + rep.vectors.cycles();

  // Residual replacement: the product's schedule and bytes with x read from DDR in place of p, then
  // r = e - q, 9 words per clock (e read; q and r off chip too when the vectors are).
  const long reset_bytes = product_bytes + dim * w + dim * w + vec_off * 2 * dim * w;
  rep.reset.compute_cycles = rep.product.compute_cycles + pipelined_loop_cycles(La, 1, per9);
  rep.reset.port_cycles = port_cycles(reset_bytes, kPcgAxiBits);
  rep.reset.dram_cycles = dram_cycles<Mem>(reset_bytes, f);

  // Set-up: read the m diagonal tiles and e, write the blocks (unless on chip) and finally delta_a; the
  // inverses run camera after camera on the row unit.
  const long setup_bytes = static_cast<long>(m) * kUBlock * w * (rep.blocks_on_chip ? 1 : 2) + 2 * dim * w;
  rep.setup.compute_cycles = static_cast<long>(m) * (ceil_div(kPcgInverseMacs, kCnp) + kCnp * (Ls + Ld)) +
                             3 * pipelined_loop_cycles(Lm + La, 1, per9);
  rep.setup.port_cycles = port_cycles(setup_bytes, kPcgAxiBits);
  rep.setup.dram_cycles = dram_cycles<Mem>(setup_bytes, f);

  rep.dsp_dedicated = kPcgRowMultipliers * Fpu::kMulDsp + (kPcgRowMultipliers + L) * Fpu::kAddDsp;
  rep.dsp_shared_extra = 0;
  rep.uram = 0;
  rep.shipped_top = false;
  return rep;
}

// ---------------------------------------------------------------------------------------------------
// The shipped top (pcg_solve_packed.hpp), its loops as the code schedules them.
//
// Operators. Each pipelined loop has its own operators, a trip's operations shared II ways (what the tool
// allocates for a loop with no ALLOCATION pragma); no operator is shared between loops. Per trip:
//   product      162 multiplies (two 9x9 products); 72 adds of the nine 9-term row sums, 81 into the
//                column lanes, 9 (L - 1) to fold them, 18 into q_j and q_k;
//   precondition 81 multiplies and 72 adds (nine 9-term row sums);
//   inverses     kPcgInverseMacs multiply-adds (divides and square roots in fabric, 0 DSP48);
//   vector loops the update 2 multiplies and 2 adds, the direction 1 and 1, the residual reset 1 add, and
//                each of the 7 inner products of pcg_iterate's text one multiplier and one adder (a trip of
//                L terms at II L).
template <class T, class Fpu = Kintex7Fpu200<T>>
constexpr int pcg_top_dsp() {
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr long P = PcgWords<T, Fpu>::kProductII, B = PcgWords<T, Fpu>::kTile, I = PcgWords<T, Fpu>::kInvertII;
  constexpr long kProductAdds = 72 + 81 + 9 * (L - 1) + 18;
  return static_cast<int>((ceil_div(162, P) + ceil_div(81, B) + ceil_div(kPcgInverseMacs, I) + 3 + 7) * Fpu::kMulDsp +
                          (ceil_div(kProductAdds, P) + ceil_div(72, B) + ceil_div(kPcgInverseMacs, I) + 3 + 1 + 7) *
                              Fpu::kAddDsp);
}

// A phase: its schedule, its busiest bundle's bytes, all its streamed bytes and its gathers (each of
// gather_bytes at a data-dependent address) against the part's memory.
template <class Mem>
StepRoofline pcg_roofline(double f, long compute, long busiest_bytes, long all_bytes, long gathers, long gather_bytes) {
  StepRoofline r;
  r.compute_cycles = compute;
  r.port_cycles = port_cycles(busiest_bytes, 512);
  r.dram_cycles = dram_cycles<Mem>(all_bytes, f) + gather_dram_cycles<Mem>(gathers, gather_bytes, f);
  return r;
}

// @param m, num_pairs   cameras and S tiles of the problem (at most the top's maxima: the caller checks)
// @param max_cameras    the top's MaxCameras (sizes its URAM)
template <class T, class Fpu = Kintex7Fpu200<T>, class Mem = Kc705Memory>
PcgCycleReport pcg_top_cycles(int m, int num_pairs, int max_cameras) {
  typedef PcgWords<T, Fpu> Wd;
  constexpr long La = Fpu::kAddLatency, Lm = Fpu::kMulLatency, Ld = Fpu::kDivLatency, Ls = Fpu::kSqrtLatency;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  constexpr long kTree9 = 4 * La;
  constexpr long kWord = 64;  // bytes of a 512-bit word
  const double f = Fpu::kClockMHz;
  const long dim = static_cast<long>(kCnp) * m, pairs = num_pairs, cams = m;
  // inner_product: trips of L terms at II L, the lanes folded by a tree (sum_in_lane_blocks).
  const long dot = pipelined_loop_cycles(Lm + La, L, ceil_div(dim, L)) + FpuStructure<Fpu>::reduction_depth(L);
  const long pass = pipelined_loop_cycles(Lm + La + 2, 1, dim);  // a read-compute-write vector loop
  PcgCycleReport rep;
  // Product: clear q, then a tile a trip (its words read at one a clock; the multiplies, the row sums and
  // q's read-add-write in the trip's depth).
  const long product_depth = Wd::kTile + kPcgUramReadLatency + Lm + kTree9 + La + 1 + FpuStructure<Fpu>::reduction_depth(L);
  const long product_compute = pipelined_loop_cycles(1, 1, dim) + pipelined_loop_cycles(product_depth, Wd::kProductII, pairs);
  const long s_bytes = pairs * Wd::kTile * kWord;
  rep.product = pcg_roofline<Mem>(f, product_compute, s_bytes, s_bytes + pairs * 8, 0, 0);
  // Preconditioner: a camera a trip, its block's words.
  const long pre_bytes = cams * Wd::kTile * kWord;
  rep.precondition = pcg_roofline<Mem>(f, pipelined_loop_cycles(Wd::kTile + Lm + kTree9 + 1, Wd::kTile, cams), pre_bytes, pre_bytes, 0, 0);
  // Vector passes of an iteration: p.q, alpha; the update; |r|; x.e and x.r; r.z; beta; the direction.
  rep.vectors = pcg_roofline<Mem>(f, dot + Ld + pass + dot + Ls + Ld + 2 * dot + dot + Ld + pass, 0, 0, 0, 0);
  rep.iteration_cycles = rep.product.cycles() + rep.precondition.cycles() + rep.vectors.cycles();
  // Residual replacement: the product of x and r = e - q.
  rep.reset = pcg_roofline<Mem>(f, product_compute + pass, s_bytes, s_bytes + pairs * 8, 0, 0);
  // Set-up, once per solve: the pair check (2 ints at II 2), the inverses (a camera every kInvertII clocks,
  // the diagonal tile gathered; the depth an inverse's chain: 9 pivots' square root and divide, a
  // substitution's 9 multiply-adds in a row for each of 9 rows, twice), e in, r = e and x = 0 (PcgInit),
  // |e|, the first preconditioning, the first direction and r.z; and at the end delta_a out and the report.
  const long invert_depth = kCnp * (Ls + Ld) + 2 * kCnp * kCnp * (Lm + La);
  const long setup_compute = pipelined_loop_cycles(3, 2, pairs) + pipelined_loop_cycles(invert_depth, Wd::kInvertII, cams) +
                             pipelined_loop_cycles(Wd::kCamera + 2, Wd::kCamera, cams) + pass + 2 * dot + Ls +
                             rep.precondition.compute_cycles + pass + pipelined_loop_cycles(Wd::kCamera + 2, Wd::kCamera, cams) + 3;
  const long setup_stream = pairs * 8 + cams * 4 + cams * Wd::kTile * kWord + 2 * cams * Wd::kCamera * kWord;
  rep.setup = pcg_roofline<Mem>(f, setup_compute, cams * Wd::kTile * kWord > pairs * 8 ? cams * Wd::kTile * kWord : pairs * 8, setup_stream, cams,
                   Wd::kTile * kWord + 8);
  rep.s_on_chip = false;
  rep.blocks_on_chip = false;
  rep.vectors_on_chip = true;
  // BRAM: the buffers the m_axi options imply (UG1399), as for every top: the pair list, the diagonal
  // indices, the tiles and e read, the blocks read and written, delta_a and the report written.
  constexpr int kRd = Mem::kAxiReadOutstanding, kRb = Mem::kAxiReadBurst;
  constexpr int kWr = Mem::kAxiWriteOutstanding, kWb = Mem::kAxiWriteBurst;
  rep.bram18k = 2 * axi_port_buffer_bram18k(kRd, kRb, 32) + 3 * axi_port_buffer_bram18k(kRd, kRb, 512) +
                2 * axi_port_buffer_bram18k(kWr, kWb, 512) + axi_port_buffer_bram18k(kWr, kWb, 64);
  rep.uram = pcg_top_uram_blocks(max_cameras);
  rep.dsp_dedicated = pcg_top_dsp<T, Fpu>();
  rep.dsp_shared_extra = rep.dsp_dedicated;  // a top of its own: nothing is shared with the engine
  rep.shipped_top = true;
  return rep;
}

}  // namespace sba
}  // namespace lmhls
