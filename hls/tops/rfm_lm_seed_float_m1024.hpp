// Vitis HLS top rfm_lm_seed_float_m1024: the RFM LM core (issue 2/3), architecture `seed`, float,
// at most 1024 matches. Configuration listed in hls/tops/shipped_tops.txt; ports in rfm_lm_top_interface.hpp.
#pragma once

#include "hls/tops/rfm_lm_top_interface.hpp"

namespace lmhls {
namespace tops {
namespace rfm_lm_seed_float_m1024_config {
using Scalar = float;
constexpr int kMaxMatches = 1024;
constexpr int kMatchWords = kMaxMatches * 4;  // m_axi depth of `matches` (x1 y1 x2 y2 per match)
// Port demand (docs/vitis_handoff.md, "Port demand"; checked by scripts/check_hls_ports.py). Declared by
// issue 9 as the top stands: LoadMatches (hls/rfm/rfm_kernel.hpp) reads a match's 4 scalars per trip at
// II=1 through this 32-bit bundle, 4 words per clock on a port that carries 1. The check expects that
// violation (--expect-violation) until issue 12 packs the matches per word.
constexpr int kAxiBits_gmem = 32;
constexpr int kAxiWords_gmem_LoadMatches = 4;
constexpr int kAxiII_gmem_LoadMatches = 1;
}  // namespace rfm_lm_seed_float_m1024_config
}  // namespace tops
}  // namespace lmhls

// Returns the LmStatus as int (0 converged, 1 max iterations, 2 singular, 3 non-finite input, 4 bad size).
// matches: normalised coordinates; weight1/2 = 1/scale^2 of each image's normalisation (rfm_types.hpp).
extern "C" int rfm_lm_seed_float_m1024(
    const float matches[lmhls::tops::rfm_lm_seed_float_m1024_config::kMaxMatches][4],
    const float f_init[lmhls::tops::kRfmFWords], float f_out[lmhls::tops::kRfmFWords],
    int counters[lmhls::tops::kRfmCounterWords], float costs[lmhls::tops::kRfmCostWords], int n, int residual,
    float weight1, float weight2, int solver, int loss, float loss_scale, float tau, float epsilon,
    int max_iterations, float fd_relative_step);
