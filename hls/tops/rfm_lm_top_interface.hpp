// Port layout shared by the RFM LM tops (hls/tops/rfm_lm_*.cpp) and their testbenches.
//
// Every RFM top has the same C signature; only the scalar type, the architecture and the maximum number
// of matches differ (they are encoded in the name). Words of the small output arrays:
#pragma once

#include "hls/rfm/rfm_kernel.hpp"

namespace lmhls {
namespace tops {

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

// The body every RFM top shares: register values into RfmParams, the kernel (its loops over matches at
// MatchII clocks per match), results into the small output arrays. Returns the LmStatus code.
template <class T, int MaxMatches, RfmArch Arch, int MatchII>
inline int run_rfm_lm_top(const RfmMatchWord<T> matches[rfm_match_words<T>(MaxMatches)], const T f_init[kRfmFWords], T f_out[kRfmFWords],
                          int counters[kRfmCounterWords], T costs[kRfmCostWords], int n, int residual, T weight1,
                          T weight2, int solver, int loss, T loss_scale, T tau, T epsilon, int max_iterations,
                          T fd_relative_step) {
  RfmParams<T> params;
  params.residual = static_cast<RfmResidual>(residual);
  params.weight1 = weight1;
  params.weight2 = weight2;
  params.lm.tau = tau;
  params.lm.epsilon = epsilon;
  params.lm.max_iterations = max_iterations;
  params.lm.solver = static_cast<LmSolver>(solver);
  params.lm.loss = static_cast<RobustLoss>(loss);
  params.lm.loss_scale = loss_scale;
  params.lm.fd_relative_step = fd_relative_step;
  const RfmResult<T> r =
      rfm_lm_kernel_words<T, MaxMatches, Arch, RfmTraits<T, Kintex7Fpu200<T>, MatchII>>(matches, n, f_init, params, f_out);
  counters[kRfmCounterIterations] = r.lm.counters.iterations;
  counters[kRfmCounterCase1] = r.lm.counters.case1;
  counters[kRfmCounterCase2] = r.lm.counters.case2;
  costs[kRfmCostInitial] = r.lm.cost_initial;
  costs[kRfmCostFinal] = r.lm.cost_final;
  costs[kRfmCostMu] = r.lm.mu_final;
  return static_cast<int>(r.lm.status);
}

}  // namespace tops
}  // namespace lmhls
