// The memory-aware SBA cycle model pinned on fixed layouts, and the packed S-tile engine (the form the
// tops synthesize) against the flat one.
//
// Every expected value below is worked out by hand from the formulas in hls/sba/sba_cycle_model.hpp and
// hls/fpu/memory_model.hpp (not copied from a run). Double precision, Kintex7Fpu200<double>:
// La 5, Lm 6, Ld = Ls 31, L = 5 lanes, reduction_depth(5) = 3 * 5 = 15, kFold = 20; depths kCameraPrologue
// 120, kProjection 124, kJacobian 151, kGramTerm = kW 11, kVInverse 64, kY = kSTerm = kRhsTerm 16,
// kBackSubTerm 51, kBackSubSolve 21. Kc705Memory at 200 MHz: 64 peak bytes/clock, 44.8 sequential
// (x 0.7), 22.4 gathered (x 0.35), 64-byte bursts, AXI latency 64. s = 8 bytes, indices 4.
// port(b) = ceil(b / 64) words on a 512-bit bundle; dram = ceil(seq / 44.8 + bursts / 22.4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/sba_cycle_model.hpp"

namespace lmhls {
namespace sba {
namespace {

// The S-tile top's m_axi buffers (hls/tops/templates/sba_stile.cpp.in; UG1399: requests in flight x burst
// beats of internal storage per port), by hand in RAMB18 512 x 36 blocks (the cheapest shape for these
// widths at depths <= 512): pairs 256 x 256 bits = 8 blocks, terms 256 x 64 bits = 2, U* and Y 256 x 512
// bits = 15 each, W 64 x (2 float / 4 double) words of 512 bits = 15, S written 16 x 16 x 512 bits = 15.
constexpr long kSTilePortBuffers = 8 + 2 + 15 + 15 + 15 + 15;

// A FIFO takes the cheapest RAMB18 shape: 256 x 512 bits is set by its width (15 blocks of 512 x 36, not
// the 8 its bits would fill), 4096 x 8 bits by its depth (2 blocks of 4K x 4, or of 2K x 9).
TEST(SbaMemoryModel, FifoBlocksFollowTheRamb18Shapes) {
  EXPECT_EQ(bram18k_fifo_blocks(256, 512), 15);
  EXPECT_EQ(bram18k_fifo_blocks(256, 64), 2);
  EXPECT_EQ(bram18k_fifo_blocks(4096, 8), 2);
  EXPECT_EQ(bram18k_fifo_blocks(16384, 1), 1);
  EXPECT_EQ(bram18k_fifo_blocks(600, 36), 2);
  EXPECT_EQ(bram18k_fifo_blocks(0, 512), 0);
  EXPECT_EQ(axi_port_buffer_bram18k(16, 16, 512), 15);
}

using Fpu = Kintex7Fpu200<double>;

void expect_cost(const StepCost& c, long compute, long port, long dram, long cycles, const char* step) {
  EXPECT_EQ(c.compute_cycles, compute) << step;
  EXPECT_EQ(c.port_cycles, port) << step;
  EXPECT_EQ(c.dram_cycles, dram) << step;
  EXPECT_EQ(c.cycles, cycles) << step;
}

// At 200 MHz the KC705 moves 44.8 B per clock in long bursts and 22.4 gathered (memory_model.hpp).
TEST(SbaMemoryModel, MemoryPacedIiIsTheLargestMultipleOfThePortsWithinTheDramClocks) {
  EXPECT_EQ(memory_paced_ii<Kc705Memory>(4, 200, 516, 128), 16);  // 11.52 + 5.71 = 17.2 clocks
  EXPECT_EQ(memory_paced_ii<Kc705Memory>(4, 200, 100, 0), 4);     // 2.2: the port's 4 words bound it
  EXPECT_EQ(memory_paced_ii<Kc705Memory>(4, 200, 358, 0), 4);     // 7.99: one 4 fits, two do not
  EXPECT_EQ(memory_paced_ii<Kc705Memory>(4, 200, 359, 0), 8);     // 8.01
  EXPECT_EQ(memory_paced_ii<Kc705Memory>(1, 200, 128, 0), 2);     // the float inverses: 2.86
}

// Layout B: one camera seeing 1000 points once each (nnz 1000), one diagonal pair of 1000 terms.
// Long streams, so the memory terms decide most steps.
TEST(SbaMemoryModel, EveryStepPinnedOnAStreamingLayout) {
  std::vector<int> point_ptr(1001);
  for (int i = 0; i <= 1000; ++i) point_ptr[i] = i;
  const int cam_ptr[2] = {0, 1000}, pair_ptr[2] = {0, 1000};
  const SbaCycleReport r = sba_iteration_cycles<Fpu>(1, 1000, cam_ptr, point_ptr.data(), 1, pair_ptr);
  // projection: compute 120 + 124 + 999 = 1243. Streams 72 (cameras), 8, 4000 (obs_point), 16000, 16000;
  // points gathered 1000 x 24 B = 1000 bursts: 64000 B, 1000 words. port max(2,1,63,250,250,1000) = 1000;
  // dram ceil(36080/44.8 + 64000/22.4) = ceil(805.36 + 2857.14) = 3663.
  expect_cost(r.cost[kStepProjection], 1243, 1000, 3663, 3663, "projection");
  // jacobian: the evaluation and linearisation pass (packed top, one call; II 8, the memory's pace in double).
  // Size check: 65, 4 B (port 1, dram 1). Camera: its 2 words, 65 + 1 = 66, and the prologue 120: 186, 128 B
  // (port 2, dram ceil(2.86) = 3). Observations: depth 2 x 64 (the point's gather waits a latency more) + 151
  // (kJacobian) + 11 (|eps|^2) + 31 (rho') + 31 (its root) + 6 (the product) + 5 (the cost's double adder) =
  // 363, so 363 + 8 x 999 = 8355; point indices 4000 B (32-bit: 1000 words), measurements 16000 B (128-bit:
  // 1000 words), records 1000 x 256 B (4000 words), points gathered 1000 x 64 B (1000 words): port 4000, dram
  // ceil(276000/44.8 + 64000/22.4) = ceil(6160.71 + 2857.14) = 9018 (9.0 per observation: II 8, the largest
  // multiple of the 4 words within). The cost: one 64-bit word, 65 (port 1, dram 1).
  expect_cost(r.cost[kStepJacobian], 65 + 186 + 8355 + 65, 1 + 2 + 4000 + 1, 1 + 3 + 9018 + 1, 65 + 186 + 9018 + 65,
              "jacobian");
  // On chip: the 4096 counts (8 BRAM18K) and the port buffers: counts and point indices 256 x 32 bits (1
  // each), cameras 256 x 512 (15), measurements 256 x 128 (4), the gather 64 x 512 (15), records 16 x 16 x
  // 512 (15), the cost 16 x 16 x 64 (2).
  EXPECT_EQ(r.cost[kStepJacobian].bram18k, 8 + 1 + 1 + 15 + 4 + 15 + 15 + 2);
  // camera_blocks (packed top, one call: 1 camera, 1000 observations; II 12, L 5 lanes, reduction_depth
  // 15). Size check: 65, 4 B (port 1, dram 1). Observations: 64 + 11 + 5 = 80, + 12 x 999 = 12068; records
  // and W 1000 x 256 B each (4000 words each), point terms 1000 x 128 B (2000 words): port 4000, dram
  // ceil(640000/44.8) = ceil(14285.71) = 14286 (14.3 per observation: II 12, the largest multiple of the 4
  // words within it). Fold: 15 + 53 = 68. Stores: U 11 words (1 + 10) and eps_a 2 (1 + 1) = 13, 832 B: port
  // 11, dram ceil(18.57) = 19.
  expect_cost(r.cost[kStepCameraBlocks], 65 + 12068 + 68 + 13, 1 + 4000 + 0 + 11, 1 + 14286 + 0 + 19,
              65 + 14286 + 68 + 19, "camera_blocks");
  // On chip: the top's 4096 counts whatever the call holds (4096 x 32 bits: 8 BRAM18K of 512 words), port
  // buffers 1 (counts) + 15 (records) + 4 x 15 (W, point terms, U, eps_a).
  EXPECT_EQ(r.cost[kStepCameraBlocks].bram18k, 8 + 76);
  // point_blocks (packed top, one call: 1000 points <= 4096, 1000 terms <= 65536; II 4: per term a record
  // and a 2-word gather take 4/44.8 + 128/22.4 = 5.8 clocks; L = ceil(5 / 4) = 2 lanes). Size check:
  // 65 + 999 = 1064, 4000 B of counts on the 32-bit bundle: port 1000, dram ceil(89.29) = 90. Trips: 500
  // groups of L 2 x K_g 1 = 1000 trips, depth 2 x 64 + 5 = 133, so 133 + 4 x 999 = 4129. Streams: records
  // 4000 B (32-bit: 1000 words), V 1000 x 128 B (2000 words), eps_b 1000 x 64 B; point terms gathered 1000 x
  // 128 B (2000 words): port 2000, dram ceil(196000/44.8 + 128000/22.4) = ceil(4375 + 5714.29) = 10090.
  expect_cost(r.cost[kStepPointBlocks], 1064 + 4129, 1000 + 2000, 90 + 10090, 1064 + 10090, "point_blocks");
  // augment: no pass of its own (the inverses and the S-tile engine damp the blocks they read).
  expect_cost(r.cost[kStepAugment], 0, 0, 0, 0, "augment");
  // v_inverse (packed top, one call of 1000 points, II 4): 64 + (13 + 64) + 4 x 999 = 4137, the damping's
  // depth 2 x 1 (compares) + 6 + 5 before the inverse's; V in and V*^-1 out 1000 x 128 B each (2000 words):
  // port 2000, dram ceil(256000/44.8) = ceil(5714.29) = 5715. On chip: the port buffers 15 + 15.
  expect_cost(r.cost[kStepVInverse], 4137, 2000, 5715, 5715, "v_inverse");
  EXPECT_EQ(r.cost[kStepVInverse].bram18k, 30);
  // y_blocks (packed top, one call of 1000 observations, II 16): 2 x 64 + 16 + 16 x 999 = 16128; point indices
  // 4000 B (32-bit: 1000 words), W in and Y out 256000 B each (4000 words), V*^-1 gathered 1000 x 128 B
  // (2 bursts: 128000 B, 2000 words): port 4000, dram ceil(516000/44.8 + 128000/22.4) = ceil(11517.86 +
  // 5714.29) = 17233, so II 16 is the largest multiple of the 4 words within it. On chip: the port
  // buffers 1 + 15 + 15 + 15.
  expect_cost(r.cost[kStepY], 16128, 4000, 17233, 17233, "y_blocks");
  EXPECT_EQ(r.cost[kStepY].bram18k, 46);
  // s_tiles (packed engine, TermII 1, W blocks of 4 words, tiles of 11). Size check: 64 + 1 = 65 (32 B,
  // port 1, dram 1). Row: U load 65 + 10 = 75 (704 B, port 11, dram 16); its damping 13 + 8 = 21 (9 entries,
  // one a clock, no memory); Y load 65 + 3999 = 4064 (256000 B,
  // port 4000, dram ceil(5714.29) = 5715) -> 5715. Pair: terms (128 + 16) + 999 + 20 = 1163, records
  // 8000 B (64-bit bundle: 1000 words), W gathered 1000 x 256 B (256000 B, 4000 words): port 4000, dram
  // ceil(8000/44.8 + 256000/22.4) = ceil(178.57 + 11428.57) = 11608 -> 11608; fold 25 + 8 = 33; store 11
  // (704 B: port 11, dram 16) -> 16.
  expect_cost(r.cost[kStepSTiles], 65 + 75 + 21 + 4064 + 1163 + 33 + 11, 1 + 11 + 0 + 4000 + 4000 + 0 + 11,
              1 + 16 + 0 + 5715 + 11608 + 0 + 16, 65 + 75 + 21 + 5715 + 11608 + 33 + 16, "s_tiles");
  EXPECT_EQ(r.engine_cycles, 65 + 75 + 21 + 4064 + 1163 + 33 + 11);
  // Y row buffer of 1000 x 27 doubles in 27 banks: 1000 x 64 bits = 4 BRAM18K per bank -> 108, plus the
  // one pair record (1 block), plus the S-tile top's m_axi buffers (kSTilePortBuffers).
  EXPECT_EQ(r.cost[kStepSTiles].bram18k, 109 + kSTilePortBuffers);
  // e_rhs (packed top, one call: 1 camera, 1000 observations; II 8, L 5 lanes, reduction_depth 15). Size
  // check: 65, 4 B (port 1, dram 1). Observations: 2 x 64 + 16 + 5 = 149, + 8 x 999 = 8141; point indices
  // 4000 B (32-bit: 1000 words), Y 256000 B (4000 words), eps_b gathered 1000 x 64 B (1000 words): port
  // 4000, dram ceil(260000/44.8 + 64000/22.4) = ceil(5803.57 + 2857.14) = 8661 (8.66 per observation: II
  // 8, the largest multiple of the 4 words within it). Store (II 8, 2 words):
  // 64 + 15 + 5 + 8 = 92, eps_a and e 128 B each (port 2, dram ceil(5.71) = 6).
  expect_cost(r.cost[kStepReducedRhs], 65 + 8141 + 92, 1 + 4000 + 2, 1 + 8661 + 6, 65 + 8661 + 92, "e_rhs");
  // On chip: the top's 4096 counts (8 BRAM18K), port buffers 1 + 1 + 15 + 15 + 15 + 15.
  EXPECT_EQ(r.cost[kStepReducedRhs].bram18k, 8 + 62);
  // s_solve (dim 9): column j = 0: 67 + 1 x 11 + 2 x 36 = 150; j = 1..7 (dot = j + 25, one pass):
  // 3 dot + 139 + dot + 11 = 4j + 250, summed 1862; j = 8 (no pass): 3 x 33 + 139 = 238. Total 2250.
  // Streams 648, 72, 72: port 11, dram ceil(792/44.8) = 18. Dense 9x9 on chip: 10 banks of 9 doubles.
  // strided_dot runs an inner product of length j as ceil(j / 5) trips of 5 products (its static lanes by
  // blocks), 5 ceil(j / 5) - j clocks more than one product a clock: column j's 3 + passes inner products add
  // (3 + passes)(5 ceil(j / 5) - j), 4 x (4 + 3 + 2 + 1 + 0 + 4 + 3) + 3 x 2 = 74 over j = 1..8: 2324.
  expect_cost(r.cost[kStepSSolve], 2324, 11, 18, 2324, "s_solve");
  EXPECT_EQ(r.cost[kStepSSolve].bram18k, 10);
  // back_substitution (packed top, one call: 1000 points <= 4096, 1000 terms <= 65536; II 16: per term
  // the record, 8 B, and gathers of 256 + 128 B take 8 / 44.8 + 384 / 22.4 = 17.3 clocks, and 16 is the
  // largest multiple of the 4 words within it; L = ceil(5 / 16) = 1 lane). Size check: 65 + 999 = 1064,
  // 4000 B of counts on the 32-bit bundle: port 1000, dram ceil(89.29) = 90. Trips: 1000 groups of L 1 x
  // K_g 1 = 1000 trips; depth 2 x 64 + 51 + 5 + 21 = 205, so 205 + 16 x 999 = 16189. Streams: point words
  // 1000 x 128 B, delta_b 1000 x 64 B, records 8000 B (64-bit bundle: 1000 words); gathers W 1000 x 256 B
  // (4000 words) and delta_a 1000 x 128 B (2000 words): port 4000, dram ceil(200000/44.8 + 384000/22.4) =
  // ceil(4464.29 + 17142.86) = 21608.
  expect_cost(r.cost[kStepBackSubstitution], 1064 + 16189, 1000 + 4000, 90 + 21608, 1064 + 21608, "back_substitution");
  // On chip: the top's 4096 counts (8 BRAM18K) and 4096 group lengths (one lane: 8), whatever the call
  // holds, port buffers 1 + 15 + 2 + 15 + 15 + 15.
  EXPECT_EQ(r.cost[kStepBackSubstitution].bram18k, 8 + 8 + 63);
  // DSP48: ceil((36 x 11 + 39 x 3) / 16) = ceil(32.06) = 33 in double; float ceil((36 x 3 + 39 x 2) / 8) =
  // ceil(23.25) = 24.
  EXPECT_EQ(back_sub_dsp<Fpu>(), 33);
  EXPECT_EQ(back_sub_dsp<Kintex7Fpu200<float>>(), 24);
  // e_rhs: ceil(27 x 14 / 8) + 8 x 5 x 3 / 8 = 48 + 15 = 63 in double; float ceil(27 x 5 / 4) + 4 x 2 = 34 + 8.
  EXPECT_EQ(e_rhs_dsp<Fpu>(), 63);
  EXPECT_EQ(e_rhs_dsp<Kintex7Fpu200<float>>(), 42);
  // y_blocks: ceil((81 x 11 + 54 x 3) / 16) = ceil(65.8) = 66 in double; float ceil((81 x 3 + 54 x 2) / 8) = 44.
  EXPECT_EQ(y_blocks_dsp<Fpu>(), 66);
  EXPECT_EQ(y_blocks_dsp<Kintex7Fpu200<float>>(), 44);
  // camera_blocks: (180 x 11 + 144 x 3) / 12 + 4 x 3 = 201 + 12 = 213 in double; float (180 x 3 + 144 x 2)
  // / 6 + 3 x 2 = 138 + 6 = 144. point_blocks: ceil(9 x 3 / 4) = 7 in double, 9 x 2 / 2 = 9 in float.
  EXPECT_EQ(camera_blocks_dsp<Fpu>(), 213);
  EXPECT_EQ(camera_blocks_dsp<Kintex7Fpu200<float>>(), 144);
  EXPECT_EQ(point_blocks_dsp<Fpu>(), 7);
  EXPECT_EQ(point_blocks_dsp<Kintex7Fpu200<float>>(), 9);
  // v_inverse: ceil((30 x 11 + 11 x 3) / 4) = ceil(90.75) = 91 in double; float (30 x 3 + 11 x 2) / 2 = 56.
  EXPECT_EQ(v_inverse_dsp<Fpu>(), 91);
  EXPECT_EQ(v_inverse_dsp<Kintex7Fpu200<float>>(), 56);
  long sum = 0;
  for (int s = 0; s < kSbaSteps; ++s) {
    EXPECT_EQ(r.steps.cycles[s], r.cost[s].cycles) << sba_step_name(s);
    sum += r.cost[s].cycles;
  }
  EXPECT_EQ(r.steps.total(), sum);
  EXPECT_TRUE(r.cost[kStepSTiles].bandwidth_bound());
  EXPECT_FALSE(r.cost[kStepSSolve].bandwidth_bound());
  // 243 useful MACs per term over 243 units x 17533 modeled cycles.
  EXPECT_DOUBLE_EQ(r.mac_utilisation, 1000.0 / 17533.0);
}

// Layout A: two cameras both seeing two points (nnz 4), pairs (0,0), (0,1), (1,1) of 2 terms each.
TEST(SbaMemoryModel, EngineAndSolvePinnedOnASmallLayout) {
  const int cam_ptr[3] = {0, 2, 4}, point_ptr[3] = {0, 2, 4}, pair_ptr[4] = {0, 2, 4, 6};
  const SbaCycleReport r = sba_iteration_cycles<Fpu>(2, 2, cam_ptr, point_ptr, 3, pair_ptr);
  // Engine. Check: 65 + 2 = 67 (96 B on the 256-bit bundle: port 3, dram 3). Per row (2 rows): U 75
  // (dram 16), its damping 13 + 8 = 21, Y 65 + 7 = 72 (512 B: port 8, dram 12) -> 168. Per pair (3): terms 144 + 1 + 20 = 165
  // (16 B of records: 2 words; 2 W gathers of 256 B: 8 words, dram ceil(0.36 + 22.86) = 24), fold 33,
  // store 11 (dram 16) -> 16: 214 per pair.
  expect_cost(r.cost[kStepSTiles], 67 + 2 * 168 + 3 * (165 + 33 + 11), 3 + 2 * (11 + 8) + 3 * (8 + 11),
              3 + 2 * (16 + 12) + 3 * (24 + 16), 67 + 2 * 168 + 3 * 214, "s_tiles");
  EXPECT_EQ(r.cost[kStepSTiles].bram18k, 27 + 1 + kSTilePortBuffers);
  // s_solve (dim 18): j = 0: 67 + 2 x 11 + 72 = 161; j >= 1: 3 (j + 25) + 139 + passes (j + 36) with
  // passes 2 for j = 1..7, 1 for j = 8..16, 0 for j = 17: 4097 + 2 x (28 + 252) + (108 + 324) = 5089.
  // Total 161 + 5089 = 5250 at one product a clock; strided_dot's trips of 5 products add
  // (3 + passes)(5 ceil(j / 5) - j) to column j: 5 x (4 + 3 + 2 + 1 + 0 + 4 + 3) + 4 x (2 + 1 + 0 + 4 + 3 + 2 +
  // 1 + 0 + 4) + 3 x 3 = 162, so 5412.
  EXPECT_EQ(r.cost[kStepSSolve].compute_cycles, 5412);
  EXPECT_EQ(r.cost[kStepSSolve].cycles, 5412);
  // projection: 2 x (120 + 125) = 490 compute-bound (its bytes need 19 clocks).
  expect_cost(r.cost[kStepProjection], 490, 4, 19, 490, "projection");
}

// The lower bound on the S-tile step's DRAM bytes, by hand, and the engine above it. Layout: 2 cameras of 2
// observations each, 3 pairs, double (W and Y blocks 4 words, tiles 11, 64 bytes a word): every Y and W
// block once (2 x 4 x 4 words), U* of both cameras and the 3 tiles once (11 x 5): 64 x 87 = 5568 bytes.
// The engine moves more: its pair and term records, and a W block per term. A point seen by k cameras has
// k observations but k(k + 1) / 2 terms, each gathering its W block: with 1000 such points of 4 views the
// W traffic alone is 10 / 4 of the bound's W part.
TEST(SbaMemoryModel, STileDramLowerBoundByHandAndTheEngineAboveIt) {
  const int cam_ptr[3] = {0, 2, 4}, point_ptr[3] = {0, 2, 4}, pair_ptr[4] = {0, 2, 4, 6};
  EXPECT_EQ((s_tile_dram_lower_bound<double>(2, cam_ptr, 3)), 5568);
  const SbaCycleReport r = sba_iteration_cycles<Fpu>(2, 2, cam_ptr, point_ptr, 3, pair_ptr);
  EXPECT_GT(r.cost[kStepSTiles].bytes, 5568);
  // Four cameras seeing every one of 1000 points: 4000 observations, 10 pairs of 1000 terms each.
  const int cams4[5] = {0, 1000, 2000, 3000, 4000};
  std::vector<int> points4(1001), pairs4(11);
  for (int i = 0; i <= 1000; ++i) points4[i] = 4 * i;
  for (int p = 0; p <= 10; ++p) pairs4[p] = 1000 * p;
  const long bound = s_tile_dram_lower_bound<double>(4, cams4, 10);
  EXPECT_EQ(bound, 64L * (2 * 4 * 4000 + 11 * (4 + 10)));
  const SbaCycleReport r4 = sba_iteration_cycles<Fpu>(4, 1000, cams4, points4.data(), 10, pairs4.data());
  const long w_gathers = 10000L * 4 * 64, w_bound = 4000L * 4 * 64;  // a W block per term, per observation
  EXPECT_GE(r4.cost[kStepSTiles].bytes, bound - w_bound + w_gathers);
}

// The shipped float top's configuration (TermII 2, FoldWidth 9) on layout B. Float: La 4, Lm 3, lanes
// ceil(4 / 2) = 2, reduction_depth(2) = 4, tail 4 + 4 = 8, kSTerm 3 + 8 = 11; W blocks 2 words, tiles 6.
// Check 65 (dram 1); U 65 + 5 = 70 (384 B: port 6, dram ceil(8.57) = 9); its damping (2 + 3 + 4) + 8 = 17;
// Y 65 + 1999 = 2064 (128000 B:
// port 2000, dram ceil(2857.14) = 2858) -> 2858; terms (128 + 11) + 2 x 999 + 8 = 2145, records 8000 B
// (1000 words), W 1000 x 128 B gathered (2000 words): dram ceil(178.57 + 5714.29) = 5893 -> 5893; fold
// (8 + 4) + 8 = 20; store 6 (dram 9) -> 9. DSP: 122 x (3 + 2) + 9 x 2 x 2 = 646 (docs, shipped_tops.txt).
TEST(SbaMemoryModel, ShippedFloatEngineVariantPinned) {
  std::vector<int> point_ptr(1001);
  for (int i = 0; i <= 1000; ++i) point_ptr[i] = i;
  const int cam_ptr[2] = {0, 1000}, pair_ptr[2] = {0, 1000};
  const SbaCycleReport r =
      sba_iteration_cycles<Kintex7Fpu200<float>, 9, 2>(1, 1000, cam_ptr, point_ptr.data(), 1, pair_ptr);
  expect_cost(r.cost[kStepSTiles], 65 + 70 + 17 + 2064 + 2145 + 20 + 6, 1 + 6 + 2000 + 2000 + 0 + 6,
              1 + 9 + 2858 + 5893 + 0 + 9, 65 + 70 + 17 + 2858 + 5893 + 20 + 9, "s_tiles float TermII 2");
  // Y row buffer 1000 x 27 floats in 27 banks: 32000 bits = 2 BRAM18K per bank -> 54, plus 1, plus the
  // port buffers (W's 64 requests x 2 words of a float block still fill 512 x 36-bit blocks: 15).
  EXPECT_EQ(r.cost[kStepSTiles].bram18k, 55 + kSTilePortBuffers);
  EXPECT_EQ(r.engine_dsp, 646);
  EXPECT_EQ(r.mac_units, 122);
}

// The S tiles in the shipped top's calls: a row whose pairs fall in two calls is loaded in each (U*_j and
// its Y blocks again), each call checks its own pair records, and the on-chip copy holds one call's.
TEST(SbaMemoryModel, STileCallsReloadTheirRowsAndHoldTheirOwnPairs) {
  // Camera 0 sees 2 points, camera 1 two more, camera 2 both of camera 1's: pairs (0,0), (1,1), (1,2), (2,2).
  const int cam_ptr[4] = {0, 2, 4, 6}, point_ptr[5] = {0, 1, 2, 4, 6}, pair_ptr[5] = {0, 2, 4, 6, 8};
  const int terms[4] = {2, 2, 2, 2}, row_obs[4] = {2, 2, 2, 2};
  const int one[2] = {0, 4}, one_rows[4] = {0, 1, 1, 2};
  const int split[3] = {0, 3, 4}, split_rows[4] = {0, 1, 1, 0};      // after (1,2): row 2 starts call 2
  const int row1_split[3] = {0, 2, 4}, row1_rows[4] = {0, 1, 0, 1};  // after (1,1): row 1 in both calls
  const auto tiles = [&](const int* first, const int* rows, int count) {
    return sba_iteration_cycles<Fpu>(3, 4, cam_ptr, point_ptr, 4, pair_ptr, STileCalls{count, first, rows, terms, row_obs, 0, 0})
        .cost[kStepSTiles];
  };
  const StepCost a = tiles(one, one_rows, 1), b = tiles(split, split_rows, 2), c = tiles(row1_split, row1_rows, 2);
  const StepCost flat = sba_iteration_cycles<Fpu>(3, 4, cam_ptr, point_ptr, 4, pair_ptr).cost[kStepSTiles];
  EXPECT_EQ(a.cycles, flat.cycles) << "one call of every pair is the uncut layout";
  // Split after (1,2): every row is loaded once as in one call, so only the second size check is new.
  const long check_one = 64 + 1 + 3, check_first = 64 + 1 + 2, check_second = 64 + 1;
  EXPECT_EQ(b.compute_cycles - a.compute_cycles, check_first + check_second - check_one);
  // Split after (1,1): row 1 is loaded in both calls: U_1 (64 + 1 + 10 in double), its damping (13 + 8) and
  // Y_1 (2 blocks of 4 words: 64 + 1 + 7) once more.
  EXPECT_EQ(c.compute_cycles - a.compute_cycles,
            (64 + 1 + 1) + (64 + 1 + 1) - check_one + (64 + 1 + 10) + (13 + 8) + (64 + 1 + 7));
  // One call's pair records on chip: 2 of 256 bits, 1 BRAM18K as for 4.
  EXPECT_EQ(c.bram18k, a.bram18k);
  // A row cut into two chunks: two records of one pair, each with its chunk's Y blocks and terms.
  const int chunked_first[2] = {0, 2}, chunked_rows[2] = {0, 1}, chunked_terms[2] = {1, 1}, chunked_obs[2] = {1, 1};
  const int one_pair_ptr[2] = {0, 2}, one_cam_ptr[2] = {0, 2};
  const StepCost whole = sba_iteration_cycles<Fpu>(1, 2, one_cam_ptr, point_ptr, 1, one_pair_ptr).cost[kStepSTiles];
  const StepCost chunks =
      sba_iteration_cycles<Fpu>(1, 2, one_cam_ptr, point_ptr, 1, one_pair_ptr,
                                STileCalls{1, chunked_first, chunked_rows, chunked_terms, chunked_obs, 0, 0})
          .cost[kStepSTiles];
  EXPECT_GT(chunks.compute_cycles, whole.compute_cycles) << "a second row load, pipeline fill, fold and store";
  // Calls that name their top's buffers price them at its maxima, whatever the problem: a Y row buffer of
  // 1024 x 27 doubles in 27 banks (1024 x 64 bits = 4 BRAM18K each: 108) and 2080 pair records of 256
  // bits (29 BRAM18K), in place of the 2 x 27 doubles (27) and 4 records (1) this problem needs.
  const StepCost at_maxima = sba_iteration_cycles<Fpu>(3, 4, cam_ptr, point_ptr, 4, pair_ptr,
                                                       STileCalls{1, one, one_rows, terms, row_obs, 1024, 2080})
                                 .cost[kStepSTiles];
  EXPECT_EQ(at_maxima.cycles, a.cycles);
  EXPECT_EQ(at_maxima.bram18k - a.bram18k, (108 + 29) - (27 + 1));
}

// The hook for the reduced solve: another solver's cost replaces the step and the totals (cycles, the
// design's buffers) follow.
TEST(SbaMemoryModel, ReplaceStepKeepsTheTotalConsistent) {
  const int cam_ptr[3] = {0, 2, 4}, point_ptr[3] = {0, 2, 4}, pair_ptr[4] = {0, 2, 4, 6};
  SbaCycleReport r = sba_iteration_cycles<Fpu>(2, 2, cam_ptr, point_ptr, 3, pair_ptr);
  const long before = r.steps.total(), bram_before = r.bram18k_design, solve_bram = r.cost[kStepSSolve].bram18k;
  StepCost pcg = zero_cost();
  pcg.compute_cycles = 100;
  pcg.cycles = 400;
  pcg.bram18k = 5000;
  replace_step(r, kStepSSolve, pcg, "pcg");
  EXPECT_EQ(r.steps.total(), before - 5412 + 400);
  EXPECT_STREQ(r.name[kStepSSolve], "pcg");
  EXPECT_EQ(r.bram18k_design, bram_before - solve_bram + 5000) << "the design's buffers: every step's summed";
}

// The packed engine gives the flat engine's tiles bit for bit on a random row-by-row layout (same
// operations, same order), and rejects records that contradict the layout. Undamped here (additive mu = 0
// leaves every entry as it is); the damping the engine applies is DeviceSTile's.
template <class T>
void packed_matches_flat() {
  constexpr int kCams = 5, kObs = 64, kPairs = 15, kTerms = 512, kRowObs = 32;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  // Points 0..11, each seen by a random subset (>= 1) of the cameras; CCS order.
  std::vector<std::vector<int>> cams_of(12);
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < kCams; ++j)
      if (rng() % 2) cams_of[i].push_back(j);
    if (cams_of[i].empty()) cams_of[i].push_back(static_cast<int>(rng() % kCams));
  }
  std::vector<int> cam_ptr(kCams + 1, 0), obs_point, obs_of(12 * kCams, -1);
  for (int j = 0; j < kCams; ++j) {
    for (int i = 0; i < 12; ++i)
      for (int c : cams_of[i])
        if (c == j) {
          obs_of[i * kCams + j] = static_cast<int>(obs_point.size());
          obs_point.push_back(i);
        }
    cam_ptr[j + 1] = static_cast<int>(obs_point.size());
  }
  std::vector<int> pair_cam, pair_ptr{0}, term_y, term_w;
  for (int j = 0; j < kCams; ++j)
    for (int k = j; k < kCams; ++k) {
      int count = 0;
      for (int i = 0; i < 12; ++i)
        if (obs_of[i * kCams + j] >= 0 && obs_of[i * kCams + k] >= 0) {
          term_y.push_back(obs_of[i * kCams + j]);
          term_w.push_back(obs_of[i * kCams + k]);
          ++count;
        }
      if (count == 0) continue;
      pair_cam.push_back(j);
      pair_cam.push_back(k);
      pair_ptr.push_back(static_cast<int>(term_y.size()));
    }
  const int nobs = cam_ptr[kCams], np = static_cast<int>(pair_cam.size() / 2);
  std::vector<T> U(81 * kCams), Y(27 * kObs), W(27 * kObs);
  for (auto& v : U) v = T(val(rng));
  for (auto& v : Y) v = T(val(rng));
  for (auto& v : W) v = T(val(rng));
  std::vector<T> S_flat(81 * kPairs, T(0));
  ASSERT_EQ((s_tile_engine<T, kCams, kObs, kPairs, kTerms, kCnp, Kintex7Fpu200<T>, 9, 2>(
                kCams, np, pair_cam.data(), pair_ptr.data(), term_y.data(), term_w.data(), U.data(), Y.data(),
                W.data(), S_flat.data())),
            SbaStatus::kOk);
  typedef STileWords<T> Wd;
  std::vector<STilePair> pairs(kPairs);
  std::vector<STileTerm> terms(kTerms);
  ASSERT_EQ((pack_s_tile_layout<kPairs, kRowObs>(np, cam_ptr.data(), pair_cam.data(), pair_ptr.data(),
                                                 term_y.data(), term_w.data(), pairs.data(), terms.data())),
            SbaStatus::kOk);
  std::vector<AxiWord512<T>> u(kCams * Wd::kTile), y(kObs * Wd::kBlock), w(kObs * Wd::kBlock), s(kPairs * Wd::kTile);
  pack_blocks<T, 81, kCams>(kCams, U.data(), u.data());
  pack_blocks<T, 27, kObs>(nobs, Y.data(), y.data());
  pack_blocks<T, 27, kObs>(nobs, W.data(), w.data());
  ASSERT_EQ((s_tile_engine_packed<T, kCams, kObs, kPairs, kTerms, kRowObs, Kintex7Fpu200<T>, 9, 2>(
                kCams, np, T(0), DampingMode::kAdditive, T(0), T(0), pairs.data(), terms.data(), u.data(), y.data(), w.data(), s.data())),
            SbaStatus::kOk);
  std::vector<T> S_packed(81 * kPairs, T(0));
  unpack_blocks<T, 81, kPairs>(np, s.data(), S_packed.data());
  EXPECT_EQ(S_packed, S_flat);
  // A row larger than the buffer: kTooLarge, nothing written.
  std::vector<AxiWord512<T>> s2(s.size());
  for (auto& word : s2)
    for (auto& v : word.v) v = T(-3);
  std::vector<STilePair> big = pairs;
  big[0].y_count = kRowObs + 1;
  EXPECT_EQ((s_tile_engine_packed<T, kCams, kObs, kPairs, kTerms, kRowObs, Kintex7Fpu200<T>, 9, 2>(
                kCams, np, T(0), DampingMode::kAdditive, T(0), T(0), big.data(), terms.data(), u.data(), y.data(), w.data(), s2.data())),
            SbaStatus::kTooLarge);
  for (const auto& word : s2)
    for (T v : word.v) ASSERT_EQ(v, T(-3));
  // A term naming a Y entry outside its row: kBadLayout (accesses clamped, inside the arrays).
  std::vector<STileTerm> bad = terms;
  bad[0].y = pairs[0].y_count;
  EXPECT_EQ((s_tile_engine_packed<T, kCams, kObs, kPairs, kTerms, kRowObs, Kintex7Fpu200<T>, 9, 2>(
                kCams, np, T(0), DampingMode::kAdditive, T(0), T(0), pairs.data(), bad.data(), u.data(), y.data(), w.data(), s2.data())),
            SbaStatus::kBadLayout);
  // Rows out of order cannot be packed.
  std::vector<int> swapped = pair_cam;
  std::swap(swapped[0], swapped[2 * (np - 1)]);
  EXPECT_EQ((pack_s_tile_layout<kPairs, kRowObs>(np, cam_ptr.data(), swapped.data(), pair_ptr.data(), term_y.data(),
                                                 term_w.data(), pairs.data(), terms.data())),
            SbaStatus::kBadLayout);
}

TEST(STilePacked, MatchesFlatEngineFloat) { packed_matches_flat<float>(); }
TEST(STilePacked, MatchesFlatEngineDouble) { packed_matches_flat<double>(); }

// The packed back substitution (the tops' form) against the flat kernel on a random point layout: the same
// terms summed in the same order per point, so delta_b agrees to the bit. Then its refusals.
template <class T>
void packed_back_substitution_matches_flat() {
  constexpr int kCams = 7, kPoints = 23, kObs = 128, kTerms = 128;
  typedef BackSubWords<T> Wd;
  constexpr int L = back_sub_lanes<T, Kintex7Fpu200<T>>();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  // Points seen by 1..kCams cameras (lists of uneven length, so lanes idle), CCS observation order.
  std::vector<std::vector<int>> cams_of(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    for (int j = 0; j < kCams; ++j)
      if (rng() % 3 == 0) cams_of[i].push_back(j);
    if (cams_of[i].empty()) cams_of[i].push_back(static_cast<int>(rng() % kCams));
  }
  std::vector<int> obs_camera, obs_point;
  for (int j = 0; j < kCams; ++j)
    for (int i = 0; i < kPoints; ++i)
      for (int c : cams_of[i])
        if (c == j) {
          obs_camera.push_back(j);
          obs_point.push_back(i);
        }
  const int nnz = static_cast<int>(obs_camera.size());
  ASSERT_LE(nnz, kObs);
  std::vector<int> point_ptr(kPoints + 1, 0), point_obs(nnz);
  for (int o = 0; o < nnz; ++o) ++point_ptr[obs_point[o] + 1];
  for (int i = 0; i < kPoints; ++i) point_ptr[i + 1] += point_ptr[i];
  std::vector<int> fill(point_ptr.begin(), point_ptr.end() - 1);
  for (int o = 0; o < nnz; ++o) point_obs[fill[obs_point[o]]++] = o;
  std::vector<T> W(27 * kObs), Vinv(9 * kPoints), eps_b(3 * kPoints), delta_a(9 * kCams);
  for (auto* v : {&W, &Vinv, &eps_b, &delta_a})
    for (auto& x : *v) x = T(val(rng));
  std::vector<T> flat(3 * kPoints, T(0));
  ASSERT_EQ((back_substitution<T, kPoints, kCams, kObs>(kPoints, point_ptr.data(), point_obs.data(),
                                                        obs_camera.data(), W.data(), Vinv.data(), eps_b.data(),
                                                        delta_a.data(), flat.data())),
            SbaStatus::kOk);
  // The packed streams of the whole problem as one call.
  std::vector<int> counts(kPoints);
  std::vector<BackSubTerm> terms(kTerms);
  ASSERT_EQ(pack_back_sub_terms(0, kPoints, L, point_ptr.data(), point_obs.data(), obs_camera.data(), counts.data(),
                                terms.data()),
            nnz);
  std::vector<T> pin(12 * kPoints);
  for (int i = 0; i < kPoints; ++i)
    for (int e = 0; e < 12; ++e) pin[12 * i + e] = e < 9 ? Vinv[9 * i + e] : eps_b[3 * i + e - 9];
  std::vector<AxiWord512<T>> pw(kPoints * Wd::kPoint), w(kObs * Wd::kBlock), da(kCams * Wd::kCamera), db(kPoints);
  pack_blocks<T, 12, kPoints>(kPoints, pin.data(), pw.data());
  pack_blocks<T, 27, kObs>(nnz, W.data(), w.data());
  pack_blocks<T, 9, kCams>(kCams, delta_a.data(), da.data());
  auto run = [&](int n, int m, const std::vector<int>& c, const std::vector<BackSubTerm>& tm) {
    return back_substitution_packed<T, kPoints, kTerms, kObs, kCams>(n, m, c.data(), tm.data(), pw.data(), w.data(),
                                                                     da.data(), db.data());
  };
  ASSERT_EQ(run(kPoints, kCams, counts, terms), SbaStatus::kOk);
  std::vector<T> packed(3 * kPoints);
  unpack_blocks<T, 3, kPoints>(kPoints, db.data(), packed.data());
  EXPECT_EQ(packed, flat);
  for (const auto& word : db)
    for (int e = 3; e < Wd::kLanes; ++e) EXPECT_EQ(word.v[e], T(0)) << "padding lanes of delta_b";
  // A run of points in the middle, as the host cuts a problem into calls: the same values.
  const int first = 5, n = 11;
  std::vector<int> sub_counts(kPoints);
  std::vector<BackSubTerm> sub_terms(kTerms);
  pack_back_sub_terms(first, n, L, point_ptr.data(), point_obs.data(), obs_camera.data(), sub_counts.data(),
                      sub_terms.data());
  pack_blocks<T, 12, kPoints>(n, pin.data() + 12 * first, pw.data());
  ASSERT_EQ(run(n, kCams, sub_counts, sub_terms), SbaStatus::kOk);
  unpack_blocks<T, 3, kPoints>(n, db.data(), packed.data());
  EXPECT_TRUE(std::equal(packed.begin(), packed.begin() + 3 * n, flat.begin() + 3 * first));
  // More terms than the top holds, or too many cameras: kTooLarge, nothing written.
  for (auto& word : db)
    for (auto& v : word.v) v = T(-3);
  std::vector<int> big = counts;
  big[0] += kTerms;
  EXPECT_EQ(run(kPoints, kCams, big, terms), SbaStatus::kTooLarge);
  big = counts;
  big[1] = -1;
  EXPECT_EQ(run(kPoints, kCams, big, terms), SbaStatus::kTooLarge);
  EXPECT_EQ(run(kPoints, kCams + 1, counts, terms), SbaStatus::kTooLarge);
  EXPECT_EQ(run(kPoints + 1, kCams, counts, terms), SbaStatus::kTooLarge);
  for (const auto& word : db)
    for (T v : word.v) ASSERT_EQ(v, T(-3));
  // A term naming a camera the call does not hold, or a W block outside the array: kBadLayout.
  std::vector<BackSubTerm> bad = terms;
  bad[3].camera = kCams - 1;
  EXPECT_EQ(run(kPoints, kCams - 1, counts, bad), SbaStatus::kBadLayout);
  bad = terms;
  bad[0].w = kObs;
  EXPECT_EQ(run(kPoints, kCams, counts, bad), SbaStatus::kBadLayout);
}

TEST(BackSubPacked, MatchesFlatKernelFloat) { packed_back_substitution_matches_flat<float>(); }
TEST(BackSubPacked, MatchesFlatKernelDouble) { packed_back_substitution_matches_flat<double>(); }

// A call's points as the host's camera runs number them: in first-use order over the observations.
// obs_local gets each observation's local point, the return value the global point of each local one.
std::vector<int> renumber_points(const std::vector<int>& obs_point, int points, std::vector<int>& obs_local) {
  std::vector<int> local(static_cast<std::size_t>(points), -1), order;
  obs_local.assign(obs_point.size(), 0);
  for (std::size_t o = 0; o < obs_point.size(); ++o) {
    int& l = local[static_cast<std::size_t>(obs_point[o])];
    if (l < 0) {
      l = static_cast<int>(order.size());
      order.push_back(obs_point[o]);
    }
    obs_local[o] = l;
  }
  return order;
}

// The packed right-hand side (the tops' form) against the flat kernel: camera lists of uneven length, the
// points renumbered into a call's local ids as the host does; the same lanes and fold, so e agrees to the
// bit. Then its refusals.
template <class T>
void packed_reduced_rhs_matches_flat() {
  constexpr int kCams = 9, kPoints = 40, kObs = 256;
  typedef ERhsWords<T> Wd;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  std::vector<int> cam_ptr{0}, obs_point;
  for (int j = 0; j < kCams; ++j) {
    const int seen = j == 4 ? 0 : 3 + static_cast<int>(rng() % 30);  // camera 4 sees nothing
    for (int k = 0; k < seen; ++k) obs_point.push_back(static_cast<int>(rng() % kPoints));
    cam_ptr.push_back(static_cast<int>(obs_point.size()));
  }
  const int nnz = cam_ptr[kCams];
  ASSERT_LE(nnz, kObs);
  std::vector<T> Y(27 * kObs), eps_a(9 * kCams), eps_b(3 * kPoints);
  for (auto* v : {&Y, &eps_a, &eps_b})
    for (auto& x : *v) x = T(val(rng));
  std::vector<T> flat(9 * kCams);
  ASSERT_EQ((reduced_rhs<T, kCams, kPoints, kObs>(kCams, cam_ptr.data(), obs_point.data(), eps_a.data(), Y.data(),
                                                   eps_b.data(), flat.data())),
            SbaStatus::kOk);
  // One call of every camera; points renumbered in first-use order, eps_b copied to match.
  std::vector<int> counts(kCams), obs_local;
  for (int j = 0; j < kCams; ++j) counts[j] = cam_ptr[j + 1] - cam_ptr[j];
  const std::vector<int> order = renumber_points(obs_point, kPoints, obs_local);
  const int np = static_cast<int>(order.size());
  std::vector<T> eb_local(3 * np);
  for (int l = 0; l < np; ++l)
    for (int c = 0; c < 3; ++c) eb_local[3 * l + c] = eps_b[3 * order[l] + c];
  std::vector<AxiWord512<T>> y(kObs * Wd::kBlock), eb(kPoints), ea(kCams * Wd::kCamera), e(kCams * Wd::kCamera);
  pack_blocks<T, 27, kObs>(nnz, Y.data(), y.data());
  pack_blocks<T, 3, kPoints>(np, eb_local.data(), eb.data());
  pack_blocks<T, 9, kCams>(kCams, eps_a.data(), ea.data());
  auto run = [&](int m, int n_points, const std::vector<int>& c, const std::vector<int>& op) {
    return reduced_rhs_packed<T, kCams, kObs, kPoints>(m, n_points, c.data(), op.data(), y.data(), eb.data(), ea.data(),
                                                      e.data());
  };
  ASSERT_EQ(run(kCams, np, counts, obs_local), SbaStatus::kOk);
  std::vector<T> packed(9 * kCams);
  unpack_blocks<T, 9, kCams>(kCams, e.data(), packed.data());
  EXPECT_EQ(packed, flat);
  for (int j = 0; j < kCams; ++j)
    for (int r = 9; r < Wd::kCamera * Wd::kLanes; ++r)
      EXPECT_EQ(e[Wd::kCamera * j + r / Wd::kLanes].v[r % Wd::kLanes], T(0)) << "padding lanes of e";
  // Too many observations, cameras or points: kTooLarge, nothing written.
  for (auto& word : e)
    for (auto& v : word.v) v = T(-3);
  std::vector<int> big = counts;
  big[0] += kObs;
  EXPECT_EQ(run(kCams, np, big, obs_local), SbaStatus::kTooLarge);
  big = counts;
  big[2] = -1;
  EXPECT_EQ(run(kCams, np, big, obs_local), SbaStatus::kTooLarge);
  EXPECT_EQ(run(kCams + 1, np, counts, obs_local), SbaStatus::kTooLarge);
  EXPECT_EQ(run(kCams, kPoints + 1, counts, obs_local), SbaStatus::kTooLarge);
  for (const auto& word : e)
    for (T v : word.v) ASSERT_EQ(v, T(-3));
  // An observation naming a point the call does not hold: kBadLayout.
  std::vector<int> bad = obs_local;
  bad[5] = np;
  EXPECT_EQ(run(kCams, np, counts, bad), SbaStatus::kBadLayout);
}

TEST(ERhsPacked, MatchesFlatKernelFloat) { packed_reduced_rhs_matches_flat<float>(); }
TEST(ERhsPacked, MatchesFlatKernelDouble) { packed_reduced_rhs_matches_flat<double>(); }

// The packed Y blocks (the tops' form) against the flat kernel: the same products, so Y agrees to the bit,
// with the points renumbered into a call's local ids as the host does. Then its refusals.
template <class T>
void packed_y_blocks_match_flat() {
  constexpr int kPoints = 30, kObs = 200;
  typedef YWords<T> Wd;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  const int nnz = 150;
  std::vector<int> obs_point(nnz);
  for (int& i : obs_point) i = static_cast<int>(rng() % kPoints);
  std::vector<T> W(27 * kObs), Vinv(9 * kPoints);
  for (auto* v : {&W, &Vinv})
    for (auto& x : *v) x = T(val(rng));
  std::vector<T> flat(27 * kObs, T(0));
  ASSERT_EQ((y_blocks<T, kPoints, kObs>(nnz, obs_point.data(), W.data(), Vinv.data(), flat.data())), SbaStatus::kOk);
  std::vector<int> obs_local;
  const std::vector<int> order = renumber_points(obs_point, kPoints, obs_local);
  const int np = static_cast<int>(order.size());
  std::vector<T> vi_local(9 * np);
  for (int l = 0; l < np; ++l)
    for (int e = 0; e < 9; ++e) vi_local[9 * l + e] = Vinv[9 * order[l] + e];
  std::vector<AxiWord512<T>> w(kObs * Wd::kBlock), vi(kPoints * Wd::kVinv), y(kObs * Wd::kBlock);
  pack_blocks<T, 27, kObs>(nnz, W.data(), w.data());
  pack_blocks<T, 9, kPoints>(np, vi_local.data(), vi.data());
  auto run = [&](int n, int n_points, const std::vector<int>& op) {
    return y_blocks_packed<T, kObs, kPoints>(n, n_points, op.data(), w.data(), vi.data(), y.data());
  };
  ASSERT_EQ(run(nnz, np, obs_local), SbaStatus::kOk);
  std::vector<T> packed(27 * kObs, T(0));
  unpack_blocks<T, 27, kObs>(nnz, y.data(), packed.data());
  EXPECT_EQ(packed, flat);
  for (int o = 0; o < nnz; ++o)
    for (int e = 27; e < Wd::kBlock * Wd::kLanes; ++e)
      EXPECT_EQ(y[Wd::kBlock * o + e / Wd::kLanes].v[e % Wd::kLanes], T(0)) << "padding lanes of Y";
  for (auto& word : y)
    for (auto& v : word.v) v = T(-3);
  EXPECT_EQ(run(kObs + 1, np, obs_local), SbaStatus::kTooLarge);
  EXPECT_EQ(run(nnz, kPoints + 1, obs_local), SbaStatus::kTooLarge);
  for (const auto& word : y)
    for (T v : word.v) ASSERT_EQ(v, T(-3));
  std::vector<int> bad = obs_local;
  bad[7] = np;
  EXPECT_EQ(run(nnz, np, bad), SbaStatus::kBadLayout);
}

TEST(YPacked, MatchesFlatKernelFloat) { packed_y_blocks_match_flat<float>(); }
TEST(YPacked, MatchesFlatKernelDouble) { packed_y_blocks_match_flat<double>(); }

// The packed inverses (the tops' form) against the flat kernel: the same arithmetic, so V*^-1 agrees to the
// bit; a singular block gives kSingular with its words 0 and every other block still written. Undamped here
// (additive mu = 0); the damping the top applies is DeviceVInverse's.
template <class T>
void packed_v_inverse_matches_flat() {
  constexpr int kPoints = 50;
  typedef VInverseWords<T> Wd;
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  std::vector<T> V(9 * kPoints);
  for (int i = 0; i < kPoints; ++i) {  // SPD: A A^T + I
    double a[9];
    for (double& x : a) x = val(rng);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        V[9 * i + 3 * r + c] = T(a[3 * r] * a[3 * c] + a[3 * r + 1] * a[3 * c + 1] + a[3 * r + 2] * a[3 * c + 2] + (r == c));
  }
  std::vector<T> flat(9 * kPoints, T(0));
  ASSERT_EQ((v_inverse<T, kPoints>(kPoints, V.data(), flat.data())), SbaStatus::kOk);
  std::vector<AxiWord512<T>> vs(kPoints * Wd::kBlock), vi(kPoints * Wd::kBlock);
  pack_blocks<T, 9, kPoints>(kPoints, V.data(), vs.data());
  ASSERT_EQ((v_inverse_packed<T, kPoints>(kPoints, T(0), DampingMode::kAdditive, T(0), T(0), vs.data(), vi.data())), SbaStatus::kOk);
  std::vector<T> packed(9 * kPoints);
  unpack_blocks<T, 9, kPoints>(kPoints, vi.data(), packed.data());
  EXPECT_EQ(packed, flat);
  for (int i = 0; i < kPoints; ++i)
    for (int e = 9; e < Wd::kBlock * Wd::kLanes; ++e)
      EXPECT_EQ(vi[Wd::kBlock * i + e / Wd::kLanes].v[e % Wd::kLanes], T(0)) << "padding lanes of V*^-1";
  // A zero block: kSingular, its words 0, the others unchanged.
  for (int e = 0; e < 9; ++e) V[9 * 3 + e] = T(0);
  pack_blocks<T, 9, kPoints>(kPoints, V.data(), vs.data());
  EXPECT_EQ((v_inverse_packed<T, kPoints>(kPoints, T(0), DampingMode::kAdditive, T(0), T(0), vs.data(), vi.data())), SbaStatus::kSingular);
  unpack_blocks<T, 9, kPoints>(kPoints, vi.data(), packed.data());
  for (int e = 0; e < 9 * kPoints; ++e)
    EXPECT_EQ(packed[e], e / 9 == 3 ? T(0) : flat[e]) << "entry " << e;
  for (auto& word : vi)
    for (auto& v : word.v) v = T(-3);
  EXPECT_EQ((v_inverse_packed<T, kPoints>(kPoints + 1, T(0), DampingMode::kAdditive, T(0), T(0), vs.data(), vi.data())), SbaStatus::kTooLarge);
  for (const auto& word : vi)
    for (T v : word.v) ASSERT_EQ(v, T(-3));
}

TEST(VInversePacked, MatchesFlatKernelFloat) { packed_v_inverse_matches_flat<float>(); }
TEST(VInversePacked, MatchesFlatKernelDouble) { packed_v_inverse_matches_flat<double>(); }

}  // namespace
}  // namespace sba
}  // namespace lmhls
