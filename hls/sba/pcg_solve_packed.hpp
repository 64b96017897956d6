// Packed form of the PCG reduced solve (pcg_solve.hpp): the solve the tops synthesize (hls/tops/sba_pcg_*),
// one call per LM step, every CG iteration on the device.
//
// What lives where. The CG's five vectors of 9m words (r, p, q = z, x = delta_a and e) are on chip for the
// whole solve, each partitioned cyclically by 9 (entry 9j + r of camera j in bank r, so a camera's 9 entries
// are one access per bank) and bound to URAM (a 72-bit URAM word holds one float or double; 4096 words a
// block): 5 x 9 x ceil(MaxCameras / 4096) blocks. Everything that grows with the pairs streams from the
// board's memory once per product: the S tiles as the S-tile engine writes them (kTile words per tile, pair
// order) and the pair list (2 ints per tile). The Schur-Jacobi blocks, 81 words per camera, are formed once
// per solve into a memory buffer and streamed once per CG iteration.
//
// Arithmetic. Every sum is the template's, term for term and in the same order: the CG is pcg_iterate_with,
// the loop pcg_solve runs; the tile product calls tile_row_sum and the rotating column lanes of
// tile_product, the preconditioner tile_row_sum on the block rows, the set-up invert_preconditioner_block.
// So on the same tiles the packed solve returns the template's delta_a and report bit for bit (tested in
// testbench/device/pcg_top_test.cpp), whatever its loops' shapes.
//
// Schedule (pcg_cycle_model.hpp, pcg_top_cycles, counts these loops):
//   PcgPackedCheckPairs   once per solve: every pair j <= k < m, 2 ints a trip at II 2;
//   PcgPackedBlocks       once per solve, a camera a trip at II kInvertII: diag_pair[j], the diagonal tile
//                         (kTile words), its inverse (invert_preconditioner_block, unrolled: its ~1000
//                         multiply-adds share kInvertII ways), the block written (kTile words);
//   PcgPackedLoadE        e in, a camera a trip (kCamera words);
//   PcgPackedProduct      q = S p: a tile a trip at II kProductII. The trip reads the tile's kTile words and its
//                         pair, forms both 9x9 products (162 multiplies, shared kProductII ways) and adds into
//                         q_j and, off the diagonal, q_k. Those adds read and write q at run-time addresses
//                         that the next trip may touch again (the next tile of row j; a row's last column k is
//                         the next row's j when k = j + 1), so the read-add-write of q must finish within a
//                         trip: kProductII = max(kTile, URAM read + adder + write);
//   PcgPackedPrecondition z = M^-1 r: a camera a trip at II kTile (the block's words);
//   pcg_iterate_with      the CG itself, pcg_iterate's loop (pcg_solve.hpp), with the two above as its product
//                         and preconditioner: its vector passes one entry a clock (inner_product, the updates);
//   PcgPackedStoreX       delta_a out, a camera a trip (kCamera words); PcgPackedStoreReport, the report.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Clocks from a URAM read request to its data, as the model assumes (the tool's pipelined URAM reads take
// 1-3 register stages; not synthesized here).
constexpr int kPcgUramReadLatency = 2;
// Words a URAM block holds (4096 x 72 bits).
constexpr int kUramWords = 4096;

// Words of the packed streams for scalar T, and the loops' IIs.
template <class T, class Fpu = Kintex7Fpu200<T>>
struct PcgWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kTile = words_per_block(kUBlock, kLanes);  // an S tile, a Schur-Jacobi block: 6, 11
  static constexpr int kCamera = words_per_block(kCnp, kLanes);   // e_j, delta_a_j: 1, 2
  // The product's trip: its tile's words, or q's read-add-write, whichever is longer.
  static constexpr int kRmw = kPcgUramReadLatency + Fpu::kAddLatency + 1;
  static constexpr int kProductII = kTile > kRmw ? kTile : kRmw;  // float 7, double 11
  // A Schur-Jacobi inverse a trip: kPcgInverseMacs multiply-adds (and 9 square roots and divides) shared
  // this many ways, 8 multipliers and 8 adders.
  static constexpr int kInvertII = 128;
  // Report words (PcgPackedStoreReport): iterations, relative residual, converged.
  static constexpr int kReport = 3;
};

// URAM blocks of the five on-chip vectors of a top of MaxCameras cameras.
constexpr long pcg_top_uram_blocks(long max_cameras) {
  return 5L * kCnp * ((max_cameras + kUramWords - 1) / kUramWords);
}

// q = S p from the streamed tiles: tile_product's sums, a tile a trip (header comment).
template <class T, int MaxCameras, int MaxPairs, class Fpu>
inline void pcg_packed_product(int m, int num_pairs, const int pair_cam[2 * MaxPairs],
                               const AxiWord512<T> s[MaxPairs * PcgWords<T, Fpu>::kTile], const T p[kCnp * MaxCameras],
                               T q[kCnp * MaxCameras]) {
  typedef PcgWords<T, Fpu> Wd;
  constexpr int kTile = Wd::kTile;
  constexpr int kProductII = Wd::kProductII;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  (void)kProductII;
PcgPackedProductClear:
  for (int i = 0; i < kCnp * m; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=kCnp*MaxCameras
#pragma HLS PIPELINE II=1
    q[i] = T(0);
  }
PcgPackedProduct:
  for (int t = 0; t < num_pairs; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
#pragma HLS PIPELINE II=kProductII
    const int j = pair_cam[2 * t], k = pair_cam[2 * t + 1];
    T tile[kUBlock], pj[kCnp], pk[kCnp];
#pragma HLS ARRAY_PARTITION variable=tile complete
#pragma HLS ARRAY_PARTITION variable=pj complete
#pragma HLS ARRAY_PARTITION variable=pk complete
    unpack_words<T, kUBlock, kTile>(s + static_cast<long>(kTile) * t, tile);
  PcgPackedProductOperands:
    for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
      pj[c] = p[kCnp * j + c];
      pk[c] = p[kCnp * k + c];
    }
    T col[L][kCnp];
#pragma HLS ARRAY_PARTITION variable=col complete dim=0
    clear_lanes<T, kCnp, L>(col);
  PcgPackedProductRows:
    for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
      T terms[kCnp];
#pragma HLS ARRAY_PARTITION variable=terms complete
      tile_column_terms<T, kCnp>(tile, r, pj[r], terms);
      add_to_rotating_lanes<T, kCnp, L>(col, terms);
      q[kCnp * j + r] += tile_row_sum<T, kCnp>(tile, r, pk);
    }
    if (j != k) {
    PcgPackedProductFold:
      for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
        q[kCnp * k + c] += fold_rotating_lane_entry<T, kCnp, L>(col, kCnp % L, c);
      }
    }
  }
}

// z = M^-1 r from the streamed blocks: block_precondition's sums, a camera a trip.
template <class T, int MaxCameras, class Fpu>
inline void pcg_packed_precondition(int m, const AxiWord512<T> minv[MaxCameras * PcgWords<T, Fpu>::kTile],
                                    const T r[kCnp * MaxCameras], T z[kCnp * MaxCameras]) {
  constexpr int kTile = PcgWords<T, Fpu>::kTile;
  constexpr int kTileWords = kTile;  // pragma argument: the tops' header name
  (void)kTileWords;
PcgPackedPrecondition:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
#pragma HLS PIPELINE II=kTileWords
    T block[kUBlock], rj[kCnp];
#pragma HLS ARRAY_PARTITION variable=block complete
#pragma HLS ARRAY_PARTITION variable=rj complete
    unpack_words<T, kUBlock, kTile>(minv + static_cast<long>(kTile) * j, block);
  PcgPackedPreconditionOperands:
    for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
      rj[c] = r[kCnp * j + c];
    }
  PcgPackedPreconditionRows:
    for (int i = 0; i < kCnp; ++i) {
#pragma HLS UNROLL
      z[kCnp * j + i] = tile_row_sum<T, kCnp>(block, i, rj);
    }
  }
}

// The packed product and preconditioner as the callables pcg_iterate_with takes.
template <class T, int MaxCameras, int MaxPairs, class Fpu>
struct PackedTileOperator {
  int m, num_pairs;
  const int* pair_cam;
  const AxiWord512<T>* s;
  void operator()(const T* p, T* q) const { pcg_packed_product<T, MaxCameras, MaxPairs, Fpu>(m, num_pairs, pair_cam, s, p, q); }
};

template <class T, int MaxCameras, class Fpu>
struct PackedBlockPreconditioner {
  int m;
  const AxiWord512<T>* minv;
  void operator()(const T* r, T* z) const { pcg_packed_precondition<T, MaxCameras, Fpu>(m, minv, r, z); }
};

// @param m, num_pairs   cameras and S tiles of the problem (<= MaxCameras, MaxPairs)
// @param pair_cam       2 per tile, (j, k) with j <= k < m, row by row (the S-tile engine's pair order)
// @param diag_pair      per camera, the index of its diagonal tile (j, j)
// @param s              the tiles, kTile words each, in pair order
// @param e              the right-hand side, kCamera words per camera
// @param tolerance, max_iterations, model_tolerance   as pcg_iterate
// @param minv           scratch of the Schur-Jacobi blocks, kTile words per camera (written, then read)
// @param x              out: delta_a, kCamera words per camera (padding lanes 0)
// @param report         out: iterations, relative residual, converged (1 or 0) as doubles
// Returns kTooLarge (nothing written) for a size above its maximum or max_iterations outside
// [0, MaxIterations]; kBadLayout (x and the report not written; the minv scratch may be) for a pair outside
// j <= k < m or a diag_pair that does not name its camera's diagonal tile; otherwise pcg_solve's status
// (kSingular, kNonFinite, kOk; x is 0 and the report 0 iterations when a Schur-Jacobi block has no scale).
template <class T, int MaxCameras, int MaxPairs, int MaxIterations, class Fpu = Kintex7Fpu200<T>>
SbaStatus pcg_solve_packed(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const int diag_pair[MaxCameras],
                           const AxiWord512<T> s[MaxPairs * PcgWords<T, Fpu>::kTile],
                           const AxiWord512<T> e_words[MaxCameras * PcgWords<T, Fpu>::kCamera], T tolerance,
                           int max_iterations, T model_tolerance, AxiWord512<T> minv[MaxCameras * PcgWords<T, Fpu>::kTile],
                           AxiWord512<T> x_words[MaxCameras * PcgWords<T, Fpu>::kCamera],
                           double report[PcgWords<T, Fpu>::kReport]) {
  typedef PcgWords<T, Fpu> Wd;
  constexpr int kTile = Wd::kTile;
  constexpr int kCamera = Wd::kCamera;
  constexpr int kCameraWords = kCamera;  // pragma argument: the tops' header name
  (void)kCameraWords;
  constexpr int kInvertII = Wd::kInvertII;
  constexpr int kMaxDim = kCnp * MaxCameras;
  (void)kInvertII;  // pragma argument: a plain constexpr name (UG1399)
  if (m < 0 || m > MaxCameras || num_pairs < 0 || num_pairs > MaxPairs || max_iterations < 0 ||
      max_iterations > MaxIterations)
    return SbaStatus::kTooLarge;
  const int dim = kCnp * m;

  // Layout first: a pair or diagonal index outside the problem would address outside the vectors.
  bool layout_ok = true;
PcgPackedCheckPairs:
  for (int t = 0; t < num_pairs; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
#pragma HLS PIPELINE II=2
    const int j = pair_cam[2 * t], k = pair_cam[2 * t + 1];
    layout_ok = layout_ok && j >= 0 && j <= k && k < m;
  }
  if (!layout_ok) return SbaStatus::kBadLayout;

  // Schur-Jacobi blocks, a camera a trip.
  bool blocks_ok = true;
PcgPackedBlocks:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
#pragma HLS PIPELINE II=kInvertII
    const int d = diag_pair[j];
    const bool named = d >= 0 && d < num_pairs && pair_cam[2 * (d >= 0 && d < num_pairs ? d : 0)] == j &&
                       pair_cam[2 * (d >= 0 && d < num_pairs ? d : 0) + 1] == j;
    layout_ok = layout_ok && named;
    T tile[kUBlock], inv[kUBlock];
#pragma HLS ARRAY_PARTITION variable=tile complete
#pragma HLS ARRAY_PARTITION variable=inv complete
    unpack_words<T, kUBlock, kTile>(s + static_cast<long>(kTile) * (named ? d : 0), tile);
    blocks_ok = invert_preconditioner_block<T, kCnp>(tile, inv) && blocks_ok;
    pack_words<T, kUBlock, kTile>(inv, minv + static_cast<long>(kTile) * j);
  }
  if (!layout_ok) return SbaStatus::kBadLayout;

  T r[kMaxDim], p[kMaxDim], q[kMaxDim], x[kMaxDim], e[kMaxDim];
#pragma HLS ARRAY_PARTITION variable=r cyclic factor=9
#pragma HLS ARRAY_PARTITION variable=p cyclic factor=9
#pragma HLS ARRAY_PARTITION variable=q cyclic factor=9
#pragma HLS ARRAY_PARTITION variable=x cyclic factor=9
#pragma HLS ARRAY_PARTITION variable=e cyclic factor=9
#pragma HLS BIND_STORAGE variable=r type=ram_2p impl=uram
#pragma HLS BIND_STORAGE variable=p type=ram_2p impl=uram
#pragma HLS BIND_STORAGE variable=q type=ram_2p impl=uram
#pragma HLS BIND_STORAGE variable=x type=ram_2p impl=uram
#pragma HLS BIND_STORAGE variable=e type=ram_2p impl=uram
PcgPackedLoadE:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
#pragma HLS PIPELINE II=kCameraWords
    T ej[kCnp];
#pragma HLS ARRAY_PARTITION variable=ej complete
    unpack_words<T, kCnp, kCamera>(e_words + static_cast<long>(kCamera) * j, ej);
  PcgPackedLoadEEntries:
    for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
      e[kCnp * j + c] = ej[c];
    }
  }
  PcgReport<T> rep;
  const PackedTileOperator<T, MaxCameras, MaxPairs, Fpu> product = {m, num_pairs, pair_cam, s};
  const PackedBlockPreconditioner<T, MaxCameras, Fpu> precondition = {m, minv};
  // e is written above for its first 9m entries and pcg_iterate_with reads no other; GCC cannot see that
  // bound through the call and takes the const pointer for a read of all kMaxDim (-Wmaybe-uninitialized).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  const SbaStatus status =
      blocks_ok ? pcg_iterate_with<T, kMaxDim, MaxIterations, PackedTileOperator<T, MaxCameras, MaxPairs, Fpu>,
                                   PackedBlockPreconditioner<T, MaxCameras, Fpu>, kCnp, Fpu>(
                      dim, product, precondition, e, tolerance, max_iterations, x, r, p, q, &rep, model_tolerance)
                : SbaStatus::kSingular;
#pragma GCC diagnostic pop
  if (!blocks_ok) {
    rep.iterations = 0;
    rep.relative_residual = T(1);
    rep.converged = false;
  PcgPackedClearX:
    for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=18 max=kMaxDim
#pragma HLS PIPELINE II=1
      x[i] = T(0);
    }
  }
PcgPackedStoreX:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
#pragma HLS PIPELINE II=kCameraWords
    T xj[kCnp];
#pragma HLS ARRAY_PARTITION variable=xj complete
  PcgPackedStoreXEntries:
    for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
      xj[c] = x[kCnp * j + c];
    }
    pack_words<T, kCnp, kCamera>(xj, x_words + static_cast<long>(kCamera) * j);
  }
  const double words[Wd::kReport] = {static_cast<double>(rep.iterations), static_cast<double>(rep.relative_residual),
                                     rep.converged ? 1.0 : 0.0};
PcgPackedStoreReport:
  for (int w = 0; w < Wd::kReport; ++w) {
#pragma HLS PIPELINE II=1
    report[w] = words[w];
  }
  return status;
}

}  // namespace sba
}  // namespace lmhls
