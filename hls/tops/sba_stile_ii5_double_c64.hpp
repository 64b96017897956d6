// Vitis HLS top sba_stile_ii5_double_c64: the SBA S-tile engine (issue 5; packed form, issue 9), double, at most 64
// cameras, one term every 5 clocks (the KC705-fitting variant).
// Configuration listed in hls/tops/shipped_tops.txt; argument meaning in hls/sba/s_tile_engine.hpp
// (s_tile_engine_packed); port demand per bundle below (checked by scripts/check_hls_ports.py, the
// convention is docs/vitis_handoff.md "Port demand").
#pragma once

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/s_tile_engine.hpp"

namespace lmhls {
namespace tops {
namespace sba_stile_ii5_double_c64_config {
using Scalar = double;
typedef lmhls::AxiWord512<double> Word;  // 8 x double, 512 bits
constexpr int kMaxCameras = 64;
constexpr int kMaxObs = 16384;     // observations (Y_ij and W_ij blocks)
constexpr int kMaxPairs = 2080;    // camera pairs j <= k: 64 * 65 / 2, every pair may share a point
constexpr int kMaxTerms = 131072;  // sum over pairs of their common points
constexpr int kMaxRowObs = 2048;   // observations of one camera (on-chip Y row buffer), terms of one pair
// Engine variant that fits the seed's KC705 (840 DSP48E1) by the repository's DSP model (docs/ba.md): a
// term enters every kTermII clocks through 243 / kTermII shared multipliers; kFoldWidth cells are folded
// per clock at the end of a tile.
constexpr int kTermII = 5;
constexpr int kFoldWidth = 9;
// Words of the packed streams: a 9x3 block takes kBlockWords words, a 9x9 tile kTileWords.
constexpr int kBlockWords = 4;
constexpr int kTileWords = 11;
constexpr int kUstarWords = kMaxCameras * kTileWords;
constexpr int kYWords = kMaxObs * kBlockWords;
constexpr int kSWords = kMaxPairs * kTileWords;
// m_axi depth per bundle, in elements of its ports: Vitis HLS expects every port of one bundle to carry
// the same interface options, depth included (UG1448, message HLS 200-466), so each bundle declares the
// largest of its ports and callers (the testbench, a co-simulation) provide arrays at least that long.
constexpr int max_of(int a, int b) { return a < b ? b : a; }
constexpr int kPairDepth = kMaxPairs;                     // gmem_pair: pair records
constexpr int kTermDepth = kMaxTerms;                     // gmem_term: term records
constexpr int kRowDepth = max_of(kUstarWords, kYWords);   // gmem_row: U* and Y, loaded when the row changes
constexpr int kWDepth = kYWords;                          // gmem_w: W blocks, one per term
constexpr int kOutDepth = kSWords;                        // gmem_out: S tiles
// Port demand (docs/vitis_handoff.md, "Port demand"): per bundle its word width, and per pipelined loop
// that moves words over it, words per trip at the loop's requested II. U* and Y share gmem_row because
// their loads run one after the other; every other stream has its own bundle.
constexpr int kAxiBits_gmem_pair = 256;
constexpr int kAxiWords_gmem_pair_STilePackedCheck = 1;
constexpr int kAxiII_gmem_pair_STilePackedCheck = 1;
constexpr int kAxiBits_gmem_term = 64;
constexpr int kAxiWords_gmem_term_STilePackedTerms = 1;
constexpr int kAxiII_gmem_term_STilePackedTerms = kTermII;
constexpr int kAxiBits_gmem_row = 512;
constexpr int kAxiWords_gmem_row_STileLoadU = 1;
constexpr int kAxiII_gmem_row_STileLoadU = 1;
constexpr int kAxiWords_gmem_row_STileLoadY = 1;
constexpr int kAxiII_gmem_row_STileLoadY = 1;
constexpr int kAxiBits_gmem_w = 512;
constexpr int kAxiWords_gmem_w_STilePackedTerms = kBlockWords;
constexpr int kAxiII_gmem_w_STilePackedTerms = kTermII;
constexpr int kAxiBits_gmem_out = 512;
constexpr int kAxiWords_gmem_out_STileStore = 1;
constexpr int kAxiII_gmem_out_STileStore = 1;
}  // namespace sba_stile_ii5_double_c64_config
}  // namespace tops
}  // namespace lmhls

// Returns the SbaStatus as int (0 ok, 1 a size exceeds a maximum above, 4 a record contradicts the layout).
extern "C" int sba_stile_ii5_double_c64(int m, int num_pairs,
                                    const lmhls::sba::STilePair pairs[lmhls::tops::sba_stile_ii5_double_c64_config::kPairDepth],
                                    const lmhls::sba::STileTerm terms[lmhls::tops::sba_stile_ii5_double_c64_config::kTermDepth],
                                    const lmhls::AxiWord512<double> ustar[lmhls::tops::sba_stile_ii5_double_c64_config::kRowDepth],
                                    const lmhls::AxiWord512<double> y[lmhls::tops::sba_stile_ii5_double_c64_config::kRowDepth],
                                    const lmhls::AxiWord512<double> w[lmhls::tops::sba_stile_ii5_double_c64_config::kWDepth],
                                    lmhls::AxiWord512<double> s[lmhls::tops::sba_stile_ii5_double_c64_config::kOutDepth]);
