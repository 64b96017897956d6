// Vitis HLS top: SBA S-tile engine, packed form, float, at most 64 cameras, TermII 2 (set_top sba_stile_ii2_float_c64).
// Interface pragmas only; everything else is the kernel template. Five m_axi bundles, one per stream that
// runs at the same time as another: pair records, term records, the row loads (U* then Y), W blocks, S
// tiles; each port's element is a packed 64..512-bit word (see the header for the port demand).
#include "hls/tops/sba_stile_ii2_float_c64.hpp"

namespace cfg = lmhls::tops::sba_stile_ii2_float_c64_config;
// m_axi depths as plain constexpr names: the form UG1399 documents for pragma arguments.
using cfg::kOutDepth;
using cfg::kPairDepth;
using cfg::kRowDepth;
using cfg::kTermDepth;
using cfg::kWDepth;

// The declared port widths are the element types' widths, and the declared words per term are the
// engine's own count (so declaration, model and datapath cannot drift apart).
static_assert(sizeof(lmhls::sba::STilePair) * 8 == cfg::kAxiBits_gmem_pair, "pair record width");
static_assert(sizeof(lmhls::sba::STileTerm) * 8 == cfg::kAxiBits_gmem_term, "term record width");
static_assert(sizeof(lmhls::AxiWord512<float>) * 8 == cfg::kAxiBits_gmem_row, "row word width");
static_assert(sizeof(lmhls::AxiWord512<float>) * 8 == cfg::kAxiBits_gmem_w, "W word width");
static_assert(sizeof(lmhls::AxiWord512<float>) * 8 == cfg::kAxiBits_gmem_out, "S word width");
static_assert(cfg::kBlockWords == lmhls::sba::STileWords<float>::kBlock, "words per 9x3 block");
static_assert(cfg::kTileWords == lmhls::sba::STileWords<float>::kTile, "words per 9x9 tile");
static_assert(cfg::kAxiWords_gmem_w_STilePackedTerms == lmhls::sba::STilePackedTraffic<float>::kWWordsPerTerm,
              "W words per term");
static_assert(cfg::kAxiWords_gmem_out_STileStore == 1 && cfg::kAxiWords_gmem_row_STileLoadY == 1,
              "row loads and tile stores move one word per trip");

extern "C" int sba_stile_ii2_float_c64(int m, int num_pairs, const lmhls::sba::STilePair pairs[cfg::kPairDepth],
                                    const lmhls::sba::STileTerm terms[cfg::kTermDepth],
                                    const lmhls::AxiWord512<float> ustar[cfg::kRowDepth],
                                    const lmhls::AxiWord512<float> y[cfg::kRowDepth],
                                    const lmhls::AxiWord512<float> w[cfg::kWDepth],
                                    lmhls::AxiWord512<float> s[cfg::kOutDepth]) {
#pragma HLS INTERFACE mode=m_axi port=pairs bundle=gmem_pair offset=slave depth=kPairDepth
#pragma HLS INTERFACE mode=m_axi port=terms bundle=gmem_term offset=slave depth=kTermDepth
#pragma HLS INTERFACE mode=m_axi port=ustar bundle=gmem_row offset=slave depth=kRowDepth
#pragma HLS INTERFACE mode=m_axi port=y bundle=gmem_row offset=slave depth=kRowDepth
#pragma HLS INTERFACE mode=m_axi port=w bundle=gmem_w offset=slave depth=kWDepth
#pragma HLS INTERFACE mode=m_axi port=s bundle=gmem_out offset=slave depth=kOutDepth
#pragma HLS INTERFACE mode=s_axilite port=m bundle=control
#pragma HLS INTERFACE mode=s_axilite port=num_pairs bundle=control
#pragma HLS INTERFACE mode=s_axilite port=pairs bundle=control
#pragma HLS INTERFACE mode=s_axilite port=terms bundle=control
#pragma HLS INTERFACE mode=s_axilite port=ustar bundle=control
#pragma HLS INTERFACE mode=s_axilite port=y bundle=control
#pragma HLS INTERFACE mode=s_axilite port=w bundle=control
#pragma HLS INTERFACE mode=s_axilite port=s bundle=control
#pragma HLS INTERFACE mode=s_axilite port=return bundle=control
  return static_cast<int>(
      lmhls::sba::s_tile_engine_packed<float, cfg::kMaxCameras, cfg::kMaxObs, cfg::kMaxPairs, cfg::kMaxTerms,
                                       cfg::kMaxRowObs, lmhls::Kintex7Fpu200<float>, cfg::kFoldWidth, cfg::kTermII>(
          m, num_pairs, pairs, terms, ustar, y, w, s));
}
