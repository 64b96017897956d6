// Algorithm 1, line 10 (seed §3.5, Algorithm 6): the S-tile engine. For every camera pair (j, k), j <= k,
// that shares at least one point it computes one 9x9 tile of the reduced camera matrix
//   S_jk = delta_jk U*_j - sum_{i in P_j cap P_k} Y_ij W_ik^T,     Y_ij = W_ij V*_i^-1,
// i.e. the Schur complement S = U* - W V*^-1 W^T, upper triangle only (S is symmetric). The seed's GPU
// kernel searches the common points of each pair at every iteration; here the host builds the pair list
// and each pair's common points ("terms") once, because the visibility never changes, and tiles with no
// common point are never listed, hence never visited.
//
// Datapath: a 9x9 array of multiply-accumulate cells. Each clock one term (Y_ij, W_ik) enters (27 + 27
// words); cell (r, c) forms the 3-term product sum Y_ij[r,:] . W_ik[c,:] (pnp = 3 multipliers and a 2-level
// adder tree) and adds it to one of L = FpuStructure<Fpu>::kAccumulatorLanes interleaved partial sums
// (term t of a tile goes to lane t mod L), so an adder of latency L accepts a new term every clock. When
// a tile's terms are done its L lanes are folded by a ceil(log2 L)-level adder tree and subtracted from
// U*_j (diagonal tiles) or from 0, FoldWidth cells per clock. Useful work: 81 * 3 = 243 MACs per term (see sba_cycle_model.hpp for
// cycles and utilisation).
//
// The function works on plain flat arrays (no heap, no STL), so a thin extern "C" top with m_axi ports can
// wrap it; sizes of every argument are stated by the template maxima below.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Cells folded per clock at the end of a tile (default of the FoldWidth parameter): 9 lane-reduction trees
// and 9 output words per clock, so a tile's fold takes 9 cycles instead of 81. The S output port must then
// carry 9 words per clock (or the tiles are buffered on chip before they are written out).
constexpr int kSTileFoldWidth = 9;

// Accumulator lanes when a term enters every TermII clocks: a lane must wait La clocks for its previous
// sum, so ceil(La / TermII) lanes keep the adder busy (L = La at full rate, 1 lane from TermII >= La).
template <class Fpu, int TermII>
constexpr int s_tile_lanes() {
  return (Fpu::kAddLatency + TermII - 1) / TermII;
}

// @tparam T           float or double
// @tparam MaxCameras  capacity of Ustar (MaxCameras * 81 words)
// @tparam MaxObs      capacity of Y and W (MaxObs * 27 words each, CCS observation order)
// @tparam MaxPairs    capacity of the pair list and of S (MaxPairs * 81 words)
// @tparam MaxTerms    capacity of term_y / term_w (sum over pairs of their common points)
// @tparam Fpu         FPU table; its adder latency sets the number of accumulator lanes
// @tparam FoldWidth   cells folded per clock when a tile ends (divides 81: 1, 3, 9, 27 or 81)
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
template <class T, int MaxCameras, int MaxObs, int MaxPairs, int MaxTerms, class Fpu = Kintex7Fpu200<T>,
          int FoldWidth = kSTileFoldWidth, int TermII = 1>
SbaStatus s_tile_engine(int m, int num_pairs, const int pair_cam[2 * MaxPairs], const int pair_ptr[MaxPairs + 1],
                        const int term_y[MaxTerms], const int term_w[MaxTerms], const T Ustar[MaxCameras * kUBlock],
                        const T Y[MaxObs * kWBlock], const T W[MaxObs * kWBlock], T S[MaxPairs * kUBlock]) {
  if (m < 0 || m > MaxCameras || num_pairs < 0 || num_pairs > MaxPairs || pair_ptr[num_pairs] > MaxTerms)
    return SbaStatus::kTooLarge;
  static_assert(FoldWidth >= 1 && kUBlock % FoldWidth == 0, "FoldWidth must divide the 81 cells of a tile");
  static_assert(TermII >= 1, "TermII must be at least one clock per term");
  constexpr int L = s_tile_lanes<Fpu, TermII>();
  T acc[L][kUBlock];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
STilePairs:
  for (int p = 0; p < num_pairs; ++p) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPairs
  STileClearLanes:
    for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
    STileClearCells:
      for (int e = 0; e < kUBlock; ++e) {
#pragma HLS UNROLL
        acc[l][e] = T(0);
      }
    }
    int lane = 0;
  STileTerms:
    for (int t = pair_ptr[p]; t < pair_ptr[p + 1]; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxTerms
#pragma HLS PIPELINE II=TermII
#pragma HLS DEPENDENCE variable=acc inter distance=L true
      const T* y = Y + kWBlock * term_y[t];
      const T* w = W + kWBlock * term_w[t];
      T* a = acc[lane];
    STileMacRows:
      for (int r = 0; r < kCnp; ++r) {
#pragma HLS UNROLL
        const T y0 = y[3 * r], y1 = y[3 * r + 1], y2 = y[3 * r + 2];
      STileMacCols:
        for (int c = 0; c < kCnp; ++c) {
#pragma HLS UNROLL
          a[kCnp * r + c] += y0 * w[3 * c] + y1 * w[3 * c + 1] + y2 * w[3 * c + 2];
        }
      }
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
    const int j = pair_cam[2 * p];
    const bool diagonal = (j == pair_cam[2 * p + 1]);
    const T* u = Ustar + kUBlock * j;
    T* s = S + kUBlock * p;
  STileFold:
    for (int e0 = 0; e0 < kUBlock; e0 += FoldWidth) {
#pragma HLS PIPELINE II=1
    STileFoldCells:
      for (int f = 0; f < FoldWidth; ++f) {
#pragma HLS UNROLL
        const int e = e0 + f;
        T v[L];
      STileFoldLanes:
        for (int l = 0; l < L; ++l) {
#pragma HLS UNROLL
          v[l] = acc[l][e];
        }
        const T sum = tree_reduce<T, L>(v);
        s[e] = (diagonal ? u[e] : T(0)) - sum;
      }
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
