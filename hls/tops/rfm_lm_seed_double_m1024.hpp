// Vitis HLS top rfm_lm_seed_double_m1024: the RFM LM core (issue 2/3), architecture `seed`, double,
// at most 1024 matches. Configuration listed in hls/tops/shipped_tops.txt; ports in rfm_lm_top_interface.hpp.
#pragma once

#include "hls/tops/rfm_lm_top_interface.hpp"

namespace lmhls {
namespace tops {
namespace rfm_lm_seed_double_m1024_config {
using Scalar = double;
constexpr int kMaxMatches = 1024;
constexpr int kMatchWords = rfm_match_words<Scalar>(kMaxMatches);  // m_axi depth of `matches`, 512-bit words
// m_axi port demand (issue 9's port contract): bundle gmem carries 512-bit words; the load loop
// LoadMatches (hls/rfm/rfm_match_buffer.hpp) reads one word per trip at II = 1.
constexpr int kAxiBits_gmem = 512;
constexpr int kAxiWords_gmem_LoadMatches = 1;
constexpr int kAxiII_gmem_LoadMatches = 1;
}  // namespace rfm_lm_seed_double_m1024_config
}  // namespace tops
}  // namespace lmhls

// Returns the LmStatus as int (0 converged, 1 max iterations, 2 singular, 3 non-finite input, 4 bad size).
// matches: normalised coordinates, packed (x1 y1 x2 y2 per match, rows in order, zero-padded word); weight1/2 = 1/scale^2 of each image's normalisation (rfm_types.hpp).
extern "C" int rfm_lm_seed_double_m1024(
    const lmhls::RfmMatchWord<double> matches[lmhls::tops::rfm_lm_seed_double_m1024_config::kMatchWords],
    const double f_init[lmhls::tops::kRfmFWords], double f_out[lmhls::tops::kRfmFWords],
    int counters[lmhls::tops::kRfmCounterWords], double costs[lmhls::tops::kRfmCostWords], int n, int residual,
    double weight1, double weight2, int solver, int loss, double loss_scale, double tau, double epsilon,
    int max_iterations, double fd_relative_step);
