// Vitis HLS top sba_stile_ii5_double_c64: the SBA S-tile engine (issue 5), double, at most 64 cameras,
// one term every 5 clocks (the KC705-fitting variant).
// Configuration listed in hls/tops/shipped_tops.txt; argument meaning in hls/sba/s_tile_engine.hpp.
#pragma once

namespace lmhls {
namespace tops {
namespace sba_stile_ii5_double_c64_config {
using Scalar = double;
constexpr int kMaxCameras = 64;
constexpr int kMaxObs = 16384;     // observations (Y_ij and W_ij blocks)
constexpr int kMaxPairs = 2080;    // camera pairs j <= k: 64 * 65 / 2, every pair may share a point
constexpr int kMaxTerms = 131072;  // sum over pairs of their common points
// Engine variant that fits the seed's KC705 (840 DSP48E1) by the repository's DSP model (docs/ba.md): a
// term enters every kTermII clocks through 243 / kTermII shared multipliers; kFoldWidth cells are folded
// per clock at the end of a tile.
constexpr int kTermII = 5;
constexpr int kFoldWidth = 9;
// Words each argument holds at the maxima.
constexpr int kPairCamWords = 2 * kMaxPairs;
constexpr int kPairPtrWords = kMaxPairs + 1;
constexpr int kUstarWords = kMaxCameras * 81;
constexpr int kBlockWords = kMaxObs * 27;
constexpr int kSWords = kMaxPairs * 81;
// m_axi depth per bundle, in elements: Vitis HLS expects every port of one bundle to carry the same
// interface options, depth included (UG1448, message HLS 200-466), so each bundle declares the largest
// of its ports and callers (the testbench, a co-simulation) provide arrays at least that long.
constexpr int max_of(int a, int b) { return a < b ? b : a; }
constexpr int kIdxDepth = max_of(max_of(kPairCamWords, kPairPtrWords), kMaxTerms);  // gmem_idx
constexpr int kBlkDepth = max_of(kUstarWords, kBlockWords);                         // gmem_blk
constexpr int kOutDepth = kSWords;                                                  // gmem_out
}  // namespace sba_stile_ii5_double_c64_config
}  // namespace tops
}  // namespace lmhls

// Returns the SbaStatus as int (0 ok, 1 a runtime size exceeds a maximum above).
extern "C" int sba_stile_ii5_double_c64(int m, int num_pairs,
                                    const int pair_cam[lmhls::tops::sba_stile_ii5_double_c64_config::kPairCamWords],
                                    const int pair_ptr[lmhls::tops::sba_stile_ii5_double_c64_config::kPairPtrWords],
                                    const int term_y[lmhls::tops::sba_stile_ii5_double_c64_config::kMaxTerms],
                                    const int term_w[lmhls::tops::sba_stile_ii5_double_c64_config::kMaxTerms],
                                    const double ustar[lmhls::tops::sba_stile_ii5_double_c64_config::kUstarWords],
                                    const double y[lmhls::tops::sba_stile_ii5_double_c64_config::kBlockWords],
                                    const double w[lmhls::tops::sba_stile_ii5_double_c64_config::kBlockWords],
                                    double s[lmhls::tops::sba_stile_ii5_double_c64_config::kSWords]);
