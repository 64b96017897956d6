// Port-demand fixture sba_devicebytes_float_c1 (see README.md).
#include "sba_devicebytes_float_c1.hpp"
#include "hls/fixture_kernel.hpp"
using fixture::kWDepth;
using fixture::kYDepth;
extern "C" float sba_devicebytes_float_c1(int n, const float y[64 * 27], const float w[64 * 27]) {
#pragma HLS INTERFACE mode=m_axi port=y bundle=gmem_y offset=slave depth=kYDepth latency=64
#pragma HLS INTERFACE mode=m_axi port=w bundle=gmem_w offset=slave depth=kWDepth latency=64
#pragma HLS INTERFACE mode=s_axilite port=n bundle=control
#pragma HLS INTERFACE mode=s_axilite port=return bundle=control
  return fixture_terms<fixture::kTermII>(n, y, w);
}
