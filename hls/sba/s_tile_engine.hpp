// Algorithm 1, line 10 (seed §3.5, Algorithm 6): the S-tile engine. For every camera pair (j, k), j <= k,
// that shares at least one point it computes one 9x9 tile of the reduced camera matrix
//   S_jk = delta_jk U*_j - sum_{i in P_j cap P_k} Y_ij W_ik^T,     Y_ij = W_ij V*_i^-1,
// i.e. the Schur complement S = U* - W V*^-1 W^T, upper triangle only (S is symmetric). The seed's GPU
// kernel searches the common points of each pair at every iteration; here the host builds the pair list
// and each pair's common points ("terms") once, because the visibility never changes, and tiles with no
// common point are never visited.
//
// Datapath: a 9x9 array of multiply-accumulate cells. Each TermII clocks one term (Y_ij, W_ik) enters
// (27 + 27 scalars); cell (r, c) forms the 3-term product sum Y_ij[r,:] . W_ik[c,:] (pnp = 3 multipliers
// and a 2-level adder tree) and adds it to one of L = ceil(La / TermII) interleaved partial sums (term t of
// a tile goes to lane t mod L), so an adder of latency La accepts a new term every TermII clocks. When a
// tile's terms are done its L lanes are folded by a ceil(log2 L)-level adder tree and subtracted from
// U*_j (diagonal tiles) or from 0, FoldWidth cells per clock. Useful work: 81 * 3 = 243 MACs per term (see
// sba_cycle_model.hpp for cycles, bytes and utilisation).
//
// Two forms share that datapath (s_tile_products and the lane fold's tree):
// - s_tile_engine: flat scalar arrays indexed by observation (the layout of sba_layout.hpp), for the host
//   and C-simulation at any size. It reads 27 + 27 scalars per term, so behind an m_axi port of one
//   scalar per clock it could not run at its II: it is not what the vendor tops synthesize.
// - s_tile_engine_packed: the form the tops (hls/tops/sba_stile_*) synthesize. Every array is a stream of
//   512-bit words (AxiWord512: 16 floats / 8 doubles), each block starting on a word; one m_axi bundle
//   per stream. Pairs come row by row (all pairs (j, k) of camera j together): when the row changes, U_j
//   and camera j's Y blocks are loaded ONCE, in one sequential burst each, into on-chip buffers (U_j's
//   diagonal damped there into U*_j: line 6 for the cameras, with no pass of its own), and every
//   pair of the row reuses them (a Y_ij is needed by every pair (j, k) whose cameras share point i). Per
//   term only the W_ik block (2 words in float, 4 in double) and an 8-byte index record arrive, which
//   fits one word per clock at TermII >= 2 (float) / >= 4 (double). Finished tiles leave through their own
//   bundle, one word per clock. Its L partial sums rotate through registers (add_to_rotating_lanes,
//   lane_schedules.hpp): every term adds to the front lane and the sum goes to the back, so no lane is
//   chosen at run time on the adders' feedback path (AMD's AR 62859 idiom); the flat form indexes its
//   lanes, the cheaper form on a CPU.
// Given the same layout and parameters both forms do the same operations in the same order, so their
// tiles are bit-identical (STilePacked in testbench/sba/sba_hw_model_test.cpp).
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/augment.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Cells folded per clock at the end of a tile (default of the FoldWidth parameter): 9 lane-reduction trees
// per clock, so a tile's fold takes 9 cycles instead of 81. The packed engine folds into an on-chip tile
// and stores it one 512-bit word per clock, so the fold never asks the output port for 9 words per clock.
constexpr int kSTileFoldWidth = 9;

// One term's products: v[9r + c] = Y[r,:] . W[c,:] (81 cells, 243 multipliers).
template <class T, int Cnp = kCnp>
inline void s_tile_products(const T y[w_block(Cnp)], const T w[w_block(Cnp)], T v[u_block(Cnp)]) {
#pragma HLS INLINE
STileMacRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
    const T y0 = y[3 * r], y1 = y[3 * r + 1], y2 = y[3 * r + 2];
  STileMacCols:
    for (int c = 0; c < Cnp; ++c) {
#pragma HLS UNROLL
      v[Cnp * r + c] = y0 * w[3 * c] + y1 * w[3 * c + 1] + y2 * w[3 * c + 2];
    }
  }
}

// One term into lane `lane` (a constant in each unrolled copy of the flat form's lane loop): acc[lane][e] += v[e].
template <class T, int L, int Cnp = kCnp>
inline void s_tile_mac(T acc[L][u_block(Cnp)], int lane, const T y[w_block(Cnp)], const T w[w_block(Cnp)]) {
#pragma HLS INLINE
  T v[u_block(Cnp)];
  s_tile_products<T, Cnp>(y, w, v);
STileMacCells:
  for (int e = 0; e < u_block(Cnp); ++e) {
#pragma HLS UNROLL
    acc[lane][e] += v[e];
  }
}

// Cell e of a finished tile: (diagonal ? U*_e : 0) - (sum of its L lanes, tree-folded).
template <class T, int L, int Cnp = kCnp>
inline T s_tile_fold_cell(const T acc[L][u_block(Cnp)], int e, bool diagonal, T u) {
#pragma HLS INLINE
  return (diagonal ? u : T(0)) - fold_lane_entry<T, u_block(Cnp), L>(acc, e);
}

// The same cell from rotating lanes (add_to_rotating_lanes) after terms whose count is next mod L: the lanes
// are put back in class order before the same tree, so the cell is the indexed form's to the bit.
template <class T, int L, int Cnp = kCnp>
inline T s_tile_fold_rotating_cell(const T acc[L][u_block(Cnp)], int next, int e, bool diagonal, T u) {
#pragma HLS INLINE
  return (diagonal ? u : T(0)) - fold_rotating_lane_entry<T, u_block(Cnp), L>(acc, next, e);
}

// ---------------------------------------------------------------------------------------------------
// Flat form.
// @tparam T           float or double
// @tparam MaxCameras  capacity of Ustar (MaxCameras * 81 words)
// @tparam MaxObs      capacity of Y and W (MaxObs * 27 words each, CCS observation order); also the
//                     largest number of terms one pair may have (checked: a pair over it is kTooLarge)
// @tparam MaxPairs    capacity of the pair list and of S (MaxPairs * 81 words)
// @tparam MaxTerms    capacity of term_y / term_w (sum over pairs of their common points)
// @tparam Cnp         camera parameters (kCnp, the BAL model; 14 for opencv_camera.hpp's)
// @tparam Fpu         FPU table; its adder latency sets the number of accumulator lanes
// @tparam FoldWidth   cells folded per clock when a tile ends (divides Cnp^2; default one tile row,
//                     kSTileFoldWidth for BAL: 1, 3, 9, 27 or 81 divide its 81)
// @tparam TermII      clocks per term: 1 is the full-rate array (243 multipliers); TermII > 1 lets the
//                     scheduler share each multiplier and adder between TermII cells (243 / TermII of
//                     each), for parts whose DSP budget cannot hold the full array (see the cycle model)
// @param m            number of cameras (<= MaxCameras)
// @param num_pairs    number of listed pairs (<= MaxPairs), ordered as the host wants S tiles stored
// @param pair_cam     pair p is (pair_cam[2p], pair_cam[2p+1]) = (j, k), j <= k
// @param pair_ptr     terms of pair p are pair_ptr[p] .. pair_ptr[p+1]-1 (pair_ptr[num_pairs] <= MaxTerms)
// @param term_y       observation index (i, j) whose Y block a term uses
// @param term_w       observation index (i, k) whose W block a term uses
// @param Ustar        damped U*_j blocks, 9x9 row-major per camera
// @param Y, W         9x3 row-major blocks per observation
// @param S            output: tile p (row-major 9x9) at S + 81 p
// Indices inside pair_cam / term_* are trusted (the host validates the layout once when building it).
// Returns kTooLarge (and writes nothing) if a runtime size exceeds its maximum.
template <class T, int MaxCameras, int MaxObs, int MaxPairs, int MaxTerms, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>,
          int FoldWidth = Cnp, int TermII = 1>
SbaStatus s_tile_engine(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const int pair_ptr[MaxPairs + 1],
                        const int term_y[MaxTerms], const int term_w[MaxTerms], const T Ustar[MaxCameras * u_block(Cnp)],
                        const T Y[MaxObs * w_block(Cnp)], const T W[MaxObs * w_block(Cnp)], T S[MaxPairs * u_block(Cnp)]) {
  if (m < 0 || m > MaxCameras || num_pairs < 0 || num_pairs > MaxPairs || pair_ptr[num_pairs] > MaxTerms)
    return SbaStatus::kTooLarge;
  static_assert(FoldWidth >= 1 && u_block(Cnp) % FoldWidth == 0, "FoldWidth must divide the cells of a tile");
  static_assert(TermII >= 1, "TermII must be at least one clock per term");
STileCheckPairs:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
#pragma HLS PIPELINE II=1
    const int count = pair_ptr[p + 1] - pair_ptr[p];
    if (count < 0 || count > MaxObs) return SbaStatus::kTooLarge;
  }
  constexpr int L = lanes_at_ii<Fpu, TermII>();
  constexpr int kAvgTerms = MaxTerms / MaxPairs;  // pragma arguments: plain constexpr names (UG1399)
  constexpr int kBlockII = L * TermII;             // L terms a trip, TermII clocks each
  (void)kAvgTerms;                                 // both used by the pragmas only
  (void)kBlockII;
  T acc[L][u_block(Cnp)];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
STilePairs:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
    clear_lanes<T, u_block(Cnp), L>(acc);
    // Term t of the pair into lane (t - first) mod L, in static lanes by blocks (hls/common/accumulator.hpp):
    // a trip takes L terms, the lane loop unrolled, so the lane index of each copy is a constant.
    const int first = pair_ptr[p], end = pair_ptr[p + 1];
  STileTermBlocks:
    for (int b = first; b < end; b += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs avg=kAvgTerms
#pragma HLS PIPELINE II=kBlockII
    STileTerms:
      for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
        const int t = b + l;
        if (t < end) s_tile_mac<T, L, Cnp>(acc, l, Y + w_block(Cnp) * term_y[t], W + w_block(Cnp) * term_w[t]);
      }
    }
    const int j = pair_cam[2 * p];
    const bool diagonal = (j == pair_cam[2 * p + 1]);
    const T* u = Ustar + u_block(Cnp) * j;
    T* s = S + u_block(Cnp) * p;
  STileFold:
    for (int e0 = 0; e0 < u_block(Cnp); e0 += FoldWidth) {
#pragma HLS PIPELINE II=1
    STileFoldCells:
      for (int f = 0; f < FoldWidth; ++f) {
#pragma HLS UNROLL
        s[e0 + f] = s_tile_fold_cell<T, L, Cnp>(acc, e0 + f, diagonal, u[e0 + f]);
      }
    }
  }
  return SbaStatus::kOk;
}

// ---------------------------------------------------------------------------------------------------
// Packed form: records and word layout.

// One listed pair, 256 bits. The pairs of camera j's row are consecutive; every pair of a row repeats the
// row's Y range (observations y_begin .. y_begin + y_count - 1, camera j's CCS range) and whether its U tile
// is damped.
struct STilePair {
  int j;           // tile row camera
  int k;           // tile column camera, k >= j
  int term_begin;  // terms term_begin .. term_end - 1 of the term list
  int term_end;
  int y_begin;     // first observation of camera j
  int y_count;     // observations of camera j (<= MaxRowObs)
  int damp_u;      // 1: the row's U tile is camera j's U_j, damped into U*_j as the row loads; 0: a zero
                   // tile, left as it is (a later chunk of a camera the host cut into chunks, s_tile_top.hpp)
  int reserved;    // padding to a power-of-two record (zero)
};

// One term, 64 bits: the Y block is the row buffer's entry y (observation y_begin + y), the W block is
// observation w.
struct STileTerm {
  int y;
  int w;
};

// Words of the packed streams for scalar T.
template <class T>
struct STileWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kBlock = words_per_block(kWBlock, kLanes);  // one Y_ij / W_ij: 2 (float), 4 (double)
  static constexpr int kTile = words_per_block(kUBlock, kLanes);   // one U*_j / S_jk: 6 (float), 11 (double)
};

// Packs `blocks` blocks of `Scalars` scalars (flat, contiguous) into words, each block starting on a word,
// padding zero (blocks <= MaxBlocks). Host-side helper (testbenches, host drivers); plain loops, no allocation.
template <class T, int Scalars, int MaxBlocks>
inline void pack_blocks(long blocks, const T* flat, AxiWord512<T>* words) {
  constexpr int lanes = AxiWord512<T>::kLanes;
  constexpr int per = words_per_block(Scalars, lanes);
PackBlocks:
  for (long b = 0; b < blocks; ++b) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxBlocks
  PackWords:
    for (int q = 0; q < per; ++q) {
    PackLanes:
      for (int l = 0; l < lanes; ++l) {
        const int e = q * lanes + l;
        words[b * per + q].v[l] = e < Scalars ? flat[b * Scalars + e] : T(0);
      }
    }
  }
}

// The inverse of pack_blocks.
template <class T, int Scalars, int MaxBlocks>
inline void unpack_blocks(long blocks, const AxiWord512<T>* words, T* flat) {
  constexpr int lanes = AxiWord512<T>::kLanes;
  constexpr int per = words_per_block(Scalars, lanes);
UnpackBlocks:
  for (long b = 0; b < blocks; ++b) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxBlocks
  UnpackCells:
    for (int e = 0; e < Scalars; ++e) flat[b * Scalars + e] = words[b * per + e / lanes].v[e % lanes];
  }
}

// Builds the packed pair and term records from the flat layout (pair_cam, pair_ptr, term_y, term_w of
// sba_layout.hpp, CCS cam_ptr). The flat pair list must be row by row (pairs of one camera j together),
// as the host's build_visibility makes it; every term_y of row j must lie in camera j's range. Returns
// kBadLayout if not, kTooLarge if a row has more than MaxRowObs observations.
template <int MaxPairs, int MaxRowObs>
inline SbaStatus pack_s_tile_layout(int num_pairs, const int cam_ptr[], const int pair_cam[], const int pair_ptr[],
                                    const int term_y[], const int term_w[], STilePair pairs[], STileTerm terms[]) {
  if (num_pairs < 0 || num_pairs > MaxPairs) return SbaStatus::kTooLarge;
  int prev_row = -1;
PackPairs:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
    const int j = pair_cam[2 * p];
    if (j < prev_row) return SbaStatus::kBadLayout;  // rows must not come back
    prev_row = j;
    STilePair& pr = pairs[p];
    pr.j = j;
    pr.k = pair_cam[2 * p + 1];
    pr.term_begin = pair_ptr[p];
    pr.term_end = pair_ptr[p + 1];
    pr.y_begin = cam_ptr[j];
    pr.y_count = cam_ptr[j + 1] - cam_ptr[j];
    pr.damp_u = 1;
    pr.reserved = 0;
    if (pr.y_count > MaxRowObs) return SbaStatus::kTooLarge;
  PackTerms:
    for (int t = pr.term_begin; t < pr.term_end; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxRowObs
      const int y = term_y[t] - pr.y_begin;
      if (y < 0 || y >= pr.y_count) return SbaStatus::kBadLayout;
      terms[t].y = y;
      terms[t].w = term_w[t];
    }
  }
  return SbaStatus::kOk;
}

// ---------------------------------------------------------------------------------------------------
// Packed form: the engine the tops synthesize.
// @tparam MaxRowObs   capacity of the on-chip Y row buffer: observations of one camera, and the largest
//                     number of terms of one pair (both checked up front: kTooLarge, nothing written)
// Other template parameters as s_tile_engine.
// @param pairs        num_pairs pair records, row by row (STilePair)
// @param terms        term records (STileTerm), pair p's at pairs[p].term_begin .. term_end - 1
// @param mu, mode, lo, hi   the LM damping (augment_blocks): U*_j is made from U_j here, as the row loads it
// @param u            U_j, the undamped block (camera_blocks), at words STileWords<T>::kTile * j ..
// @param y, w         Y_ij / W_ij of observation o at words STileWords<T>::kBlock * o ..
// @param s            output: tile p at words STileWords<T>::kTile * p .. (padding lanes written as 0)
// Returns kTooLarge (nothing written) if a size exceeds its maximum, kBadLayout (tiles undefined) if a
// term names a Y entry outside its row or a W block outside MaxObs (the access is clamped, never outside
// the arrays).
template <class T, int MaxCameras, int MaxObs, int MaxPairs, int MaxTerms, int MaxRowObs, class Fpu = Kintex7Fpu200<T>,
          int FoldWidth = kSTileFoldWidth, int TermII = 2>
SbaStatus s_tile_engine_packed(int m, int num_pairs, T mu, DampingMode mode, T lo, T hi, const STilePair pairs[MaxPairs],
                               const STileTerm terms[MaxTerms], const AxiWord512<T> u[MaxCameras * STileWords<T>::kTile],
                               const AxiWord512<T> y[MaxObs * STileWords<T>::kBlock],
                               const AxiWord512<T> w[MaxObs * STileWords<T>::kBlock],
                               AxiWord512<T> s[MaxPairs * STileWords<T>::kTile]) {
  static_assert(FoldWidth >= 1 && kUBlock % FoldWidth == 0, "FoldWidth must divide the 81 cells of a tile");
  static_assert(TermII >= 1, "TermII must be at least one clock per term");
  static_assert(MaxRowObs >= 1 && MaxRowObs <= MaxObs, "the Y row buffer holds 1 .. MaxObs blocks");
  constexpr int kLanes = STileWords<T>::kLanes;
  constexpr int kBlock = STileWords<T>::kBlock;
  constexpr int kTile = STileWords<T>::kTile;
  if (m < 0 || m > MaxCameras || num_pairs < 0 || num_pairs > MaxPairs) return SbaStatus::kTooLarge;
  // Sizes first, so that nothing is written when one is out of range: one pair record per clock, in one
  // burst, into an on-chip copy (so the pass below never waits an AXI latency for a record).
  STilePair pbuf[MaxPairs];
STilePackedCheck:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
#pragma HLS PIPELINE II=1
    const STilePair pr = pairs[p];
    pbuf[p] = pr;
    if (pr.j < 0 || pr.j >= m || pr.k < pr.j || pr.k >= m || pr.term_begin < 0 || pr.term_end < pr.term_begin ||
        pr.term_end > MaxTerms || pr.term_end - pr.term_begin > MaxRowObs || pr.y_begin < 0 || pr.y_count < 0 ||
        pr.y_count > MaxRowObs || pr.y_begin > MaxObs - pr.y_count)
      return SbaStatus::kTooLarge;
  }
  constexpr int L = lanes_at_ii<Fpu, TermII>();
  constexpr int kAvgTerms = MaxTerms / MaxPairs;       // pragma arguments: plain constexpr names (UG1399)
  constexpr int kBlockWords = kBlock;                  // (the tops' headers declare the Y load's II by it)
  (void)kAvgTerms;  // both used by pragmas only
  (void)kBlockWords;
  T acc[L][kUBlock];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  T ubuf[kUBlock];
#pragma HLS ARRAY_PARTITION variable=ubuf complete
  T tile[kUBlock];
#pragma HLS ARRAY_PARTITION variable=tile complete
  T ybuf[MaxRowObs][kWBlock];
#pragma HLS ARRAY_PARTITION variable=ybuf complete dim=2
  // U's shift register (below): cleared once, since every row's kTile words then overwrite all of it.
  T ushift[kTile * kLanes];
#pragma HLS ARRAY_PARTITION variable=ushift complete
STileClearUShift:
  for (int i = 0; i < kTile * kLanes; ++i) {
#pragma HLS UNROLL
    ushift[i] = T(0);
  }
  bool bad = false;
  int row = -1;
STilePackedPairs:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
    const STilePair pr = pbuf[p];
    if (pr.j != row) {
      // New row: U_j and camera j's Y blocks, one sequential burst each, one word per clock, every scalar
      // written to a bank fixed at compile time (ubuf and ybuf's second index are register banks): U's
      // words enter a shift register (a word shifts the earlier ones down by kLanes), so after kTile
      // words word q sits at q kLanes; Y is one block (kBlock words) per iteration of a loop pipelined at
      // II = kBlockWords, the word loop unrolled inside.
    STileLoadU:
      for (int q = 0; q < kTile; ++q) {
#pragma HLS PIPELINE II=1
        const AxiWord512<T> word = u[kTile * pr.j + q];
      STileLoadUShift:
        for (int i = 0; i < (kTile - 1) * kLanes; ++i) {
#pragma HLS UNROLL
          ushift[i] = ushift[i + kLanes];
        }
      STileLoadULanes:
        for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
          ushift[(kTile - 1) * kLanes + l] = word.v[l];
        }
      }
    STileLoadUCopy:
      for (int i = 0; i < kUBlock; ++i) {
#pragma HLS UNROLL
        ubuf[i] = ushift[i];
      }
      // Line 6 for camera j: its 9 diagonal entries damped one per clock (one fabric multiplier and adder;
      // the write's bank follows d, a decode outside every accumulation's feedback path).
      if (pr.damp_u != 0) {
      STileDampU:
        for (int d = 0; d < kCnp; ++d) {
#pragma HLS PIPELINE II=1
          ubuf[(kCnp + 1) * d] = damped_diagonal(ushift[(kCnp + 1) * d], mu, mode, lo, hi);
        }
      }
    STileLoadY:
      for (int b = 0; b < pr.y_count; ++b) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxRowObs
#pragma HLS PIPELINE II=kBlockWords
        unpack_words<T, kWBlock, kBlock>(y + static_cast<long>(kBlock) * (pr.y_begin + b), ybuf[b]);
      }
      row = pr.j;
    }
    clear_lanes<T, kUBlock, L>(acc);
    int lane = 0;
  STilePackedTerms:
    for (int t = pr.term_begin; t < pr.term_end; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxRowObs avg=kAvgTerms
#pragma HLS PIPELINE II=TermII
      const STileTerm tm = terms[t];
      const bool y_ok = tm.y >= 0 && tm.y < pr.y_count;
      const bool w_ok = tm.w >= 0 && tm.w < MaxObs;
      bad = bad || !y_ok || !w_ok;
      const long wbase = static_cast<long>(kBlock) * (w_ok ? tm.w : 0);
      T wb[kWBlock];
#pragma HLS ARRAY_PARTITION variable=wb complete
      unpack_words<T, kWBlock, kBlock>(w + wbase, wb);
      T v[kUBlock];
#pragma HLS ARRAY_PARTITION variable=v complete
      s_tile_products<T>(ybuf[y_ok ? tm.y : 0], wb, v);
      add_to_rotating_lanes<T, kUBlock, L>(acc, v);
      lane = (lane == L - 1) ? 0 : lane + 1;  // terms so far mod L: where the fold finds each class
    }
    const bool diagonal = (pr.j == pr.k);
  STilePackedFold:
    for (int e0 = 0; e0 < kUBlock; e0 += FoldWidth) {
#pragma HLS PIPELINE II=1
    STilePackedFoldCells:
      for (int f = 0; f < FoldWidth; ++f) {
#pragma HLS UNROLL
        tile[e0 + f] = s_tile_fold_rotating_cell<T, L>(acc, lane, e0 + f, diagonal, ubuf[e0 + f]);
      }
    }
  STileStore:
    for (int q = 0; q < kTile; ++q) {
#pragma HLS PIPELINE II=1
      AxiWord512<T> word;
    STileStoreLanes:
      for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
        word.v[l] = q * kLanes + l < kUBlock ? tile[q * kLanes + l] : T(0);
      }
      s[static_cast<long>(kTile) * p + q] = word;
    }
  }
  return bad ? SbaStatus::kBadLayout : SbaStatus::kOk;
}

// Words each packed stream moves, per the engine above (the cycle model and the tops' port declarations
// use these): per term, one index record and one W block; per row, one U tile and the row's Y blocks;
// per pair, one pair record (read once, by the size check, into the on-chip copy) and one S tile.
template <class T>
struct STilePackedTraffic {
  static constexpr int kWWordsPerTerm = STileWords<T>::kBlock;
  static constexpr int kTermRecordsPerTerm = 1;
  static constexpr int kSWordsPerTile = STileWords<T>::kTile;
  static constexpr int kUWordsPerRow = STileWords<T>::kTile;  // U_j, damped on chip
  static constexpr int kYWordsPerObs = STileWords<T>::kBlock;
};

}  // namespace sba
}  // namespace lmhls
