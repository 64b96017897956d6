// Vitis HLS top rfm_lm_seed_float_m1024: RFM LM core, architecture `seed`, float, at most 1024 matches.
// Interface pragmas only; everything else is the kernel template. The matches stream in over one AXI
// master as packed 512-bit words (4 float or 2 double matches per beat, rfm_match_buffer.hpp), one
// word per clock; F_init, F_out, the counters and the costs are a few words each and sit in the AXI4-Lite
// register map with the scalars (arrays are allowed on s_axilite).
#include "hls/tops/rfm_lm_seed_float_m1024.hpp"

#include "hls/tops/rfm_lm_top_interface.hpp"

namespace cfg = lmhls::tops::rfm_lm_seed_float_m1024_config;
// The m_axi depth (in words) as a plain constexpr name: the form UG1399 documents for pragma arguments.
using cfg::kMatchWords;
// Port demand (issue 9's port contract, checked by scripts/check_hls_ports.py): the word type is the declared
// bundle width, and LoadMatches moves the number of words per trip the header declares.
static_assert(sizeof(lmhls::RfmMatchWord<float>) * 8 == cfg::kAxiBits_gmem, "one match word is one gmem beat");
static_assert(cfg::kAxiWords_gmem_LoadMatches == 1 && cfg::kAxiII_gmem_LoadMatches == 1,
              "load_match_words reads one word per trip at II = 1");

extern "C" int rfm_lm_seed_float_m1024(const lmhls::RfmMatchWord<float> matches[cfg::kMatchWords],
                                       const float f_init[lmhls::tops::kRfmFWords],
                                       float f_out[lmhls::tops::kRfmFWords],
                                       int counters[lmhls::tops::kRfmCounterWords],
                                       float costs[lmhls::tops::kRfmCostWords], int n, int residual,
                                       float weight1, float weight2, int solver, int loss, float loss_scale,
                                       float tau, float epsilon, int max_iterations, float fd_relative_step) {
#pragma HLS INTERFACE mode=m_axi port=matches bundle=gmem offset=slave depth=kMatchWords
#pragma HLS INTERFACE mode=s_axilite port=matches bundle=control
#pragma HLS INTERFACE mode=s_axilite port=f_init bundle=control
#pragma HLS INTERFACE mode=s_axilite port=f_out bundle=control
#pragma HLS INTERFACE mode=s_axilite port=counters bundle=control
#pragma HLS INTERFACE mode=s_axilite port=costs bundle=control
#pragma HLS INTERFACE mode=s_axilite port=n bundle=control
#pragma HLS INTERFACE mode=s_axilite port=residual bundle=control
#pragma HLS INTERFACE mode=s_axilite port=weight1 bundle=control
#pragma HLS INTERFACE mode=s_axilite port=weight2 bundle=control
#pragma HLS INTERFACE mode=s_axilite port=solver bundle=control
#pragma HLS INTERFACE mode=s_axilite port=loss bundle=control
#pragma HLS INTERFACE mode=s_axilite port=loss_scale bundle=control
#pragma HLS INTERFACE mode=s_axilite port=tau bundle=control
#pragma HLS INTERFACE mode=s_axilite port=epsilon bundle=control
#pragma HLS INTERFACE mode=s_axilite port=max_iterations bundle=control
#pragma HLS INTERFACE mode=s_axilite port=fd_relative_step bundle=control
#pragma HLS INTERFACE mode=s_axilite port=return bundle=control
  return lmhls::tops::run_rfm_lm_top<float, cfg::kMaxMatches, lmhls::RfmArch::kSeed>(
      matches, f_init, f_out, counters, costs, n, residual, weight1, weight2, solver, loss, loss_scale, tau, epsilon,
      max_iterations, fd_relative_step);
}
