// Port-demand fixture sba_wrongii_float_c1 (see README.md).
#include "sba_wrongii_float_c1.hpp"
#include "hls/fixture_kernel.hpp"
extern "C" float sba_wrongii_float_c1(int n, const float y[64 * 27], const float w[64 * 27]) {
#pragma HLS INTERFACE mode=m_axi port=y bundle=gmem_blk offset=slave depth=1728
#pragma HLS INTERFACE mode=m_axi port=w bundle=gmem_blk offset=slave depth=1728
#pragma HLS INTERFACE mode=s_axilite port=n bundle=control
#pragma HLS INTERFACE mode=s_axilite port=return bundle=control
  return fixture_terms<fixture::kTermII>(n, y, w);
}
