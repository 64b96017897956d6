// Port layout shared by the RFM LM tops (hls/tops/rfm_lm_*.cpp) and their testbenches.
//
// Every RFM top has the same C signature; only the scalar type, the architecture and the maximum number
// of matches differ (they are encoded in the name). Words of the small output arrays:
#pragma once

namespace lmhls::tops {

// counters[]: LmCounters of the run (seed Table 6).
constexpr int kRfmCounterIterations = 0;
constexpr int kRfmCounterCase1 = 1;
constexpr int kRfmCounterCase2 = 2;
constexpr int kRfmCounterWords = 3;

// costs[]: sum rho(f_i^2) at the start and at the end (normalised, weighted coordinates), final mu.
constexpr int kRfmCostInitial = 0;
constexpr int kRfmCostFinal = 1;
constexpr int kRfmCostMu = 2;
constexpr int kRfmCostWords = 3;

constexpr int kRfmFWords = 9;  // F_init / F_out, row-major, m2^T F m1 = 0

}  // namespace lmhls::tops
