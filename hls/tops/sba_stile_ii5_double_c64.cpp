// Vitis HLS top: SBA S-tile engine, double, at most 64 cameras, TermII 5 (set_top sba_stile_ii5_double_c64).
// Interface pragmas only; everything else is the kernel template. Index arrays share one AXI master,
// the block inputs a second one (so a term's Y and W reads do not queue behind index reads), the S tiles
// a third; each bundle has one depth (see the header).
#include "hls/tops/sba_stile_ii5_double_c64.hpp"

#include "hls/sba/s_tile_engine.hpp"

namespace cfg = lmhls::tops::sba_stile_ii5_double_c64_config;
// m_axi depths as plain constexpr names: the form UG1399 documents for pragma arguments.
using cfg::kBlkDepth;
using cfg::kIdxDepth;
using cfg::kOutDepth;

extern "C" int sba_stile_ii5_double_c64(int m, int num_pairs, const int pair_cam[cfg::kPairCamWords],
                                    const int pair_ptr[cfg::kPairPtrWords], const int term_y[cfg::kMaxTerms],
                                    const int term_w[cfg::kMaxTerms], const double ustar[cfg::kUstarWords],
                                    const double y[cfg::kBlockWords], const double w[cfg::kBlockWords],
                                    double s[cfg::kSWords]) {
#pragma HLS INTERFACE mode=m_axi port=pair_cam bundle=gmem_idx offset=slave depth=kIdxDepth
#pragma HLS INTERFACE mode=m_axi port=pair_ptr bundle=gmem_idx offset=slave depth=kIdxDepth
#pragma HLS INTERFACE mode=m_axi port=term_y bundle=gmem_idx offset=slave depth=kIdxDepth
#pragma HLS INTERFACE mode=m_axi port=term_w bundle=gmem_idx offset=slave depth=kIdxDepth
#pragma HLS INTERFACE mode=m_axi port=ustar bundle=gmem_blk offset=slave depth=kBlkDepth
#pragma HLS INTERFACE mode=m_axi port=y bundle=gmem_blk offset=slave depth=kBlkDepth
#pragma HLS INTERFACE mode=m_axi port=w bundle=gmem_blk offset=slave depth=kBlkDepth
#pragma HLS INTERFACE mode=m_axi port=s bundle=gmem_out offset=slave depth=kOutDepth
#pragma HLS INTERFACE mode=s_axilite port=m bundle=control
#pragma HLS INTERFACE mode=s_axilite port=num_pairs bundle=control
#pragma HLS INTERFACE mode=s_axilite port=pair_cam bundle=control
#pragma HLS INTERFACE mode=s_axilite port=pair_ptr bundle=control
#pragma HLS INTERFACE mode=s_axilite port=term_y bundle=control
#pragma HLS INTERFACE mode=s_axilite port=term_w bundle=control
#pragma HLS INTERFACE mode=s_axilite port=ustar bundle=control
#pragma HLS INTERFACE mode=s_axilite port=y bundle=control
#pragma HLS INTERFACE mode=s_axilite port=w bundle=control
#pragma HLS INTERFACE mode=s_axilite port=s bundle=control
#pragma HLS INTERFACE mode=s_axilite port=return bundle=control
  return static_cast<int>(
      lmhls::sba::s_tile_engine<double, cfg::kMaxCameras, cfg::kMaxObs, cfg::kMaxPairs, cfg::kMaxTerms,
                                lmhls::Kintex7Fpu200<double>, cfg::kFoldWidth, cfg::kTermII>(
          m, num_pairs, pair_cam, pair_ptr, term_y, term_w, ustar, y, w, s));
}
