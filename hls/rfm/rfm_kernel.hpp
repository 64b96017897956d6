// Entry point of the RFM kernel: refine a fundamental matrix from n matches with the LM core.
//
// @tparam T           float or double
// @tparam MaxMatches  maximum number of matches (on-chip storage); runtime 8 <= n <= MaxMatches
// @tparam Arch        RfmArch::kSeed or RfmArch::kStream (hardware structure differs)
// @tparam Traits      RfmTraits<T, Fpu>: FPU table, accumulator lanes, II of the loops over matches
//
// matches[i] = (x1, y1, x2, y2) in normalised coordinates (rfm_lm_kernel), or the same bytes as packed
// 512-bit words (rfm_lm_kernel_words, the entry of the hardware tops) (see RfmParams for pixel weights);
// F_init row-major with m2^T F m1 = 0. F_out receives the refined rank-2 F (row-major, any scale), or
// zeros when the status is kInvalidSize / kNonFiniteInput: the kernel never returns a non-finite F.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/rfm/rfm_traits.hpp"
#include "hls/lm/lm_core.hpp"
#include "hls/rfm/rfm_objective_seed.hpp"
#include "hls/rfm/rfm_match_buffer.hpp"
#include "hls/rfm/rfm_objective_stream.hpp"
#include "hls/rfm/rfm_types.hpp"

namespace lmhls {

template <class T, int MaxMatches, RfmArch Arch, class Traits>
struct RfmObjectiveOf {
  using type = RfmSeedObjective<T, MaxMatches, Traits>;
};
template <class T, int MaxMatches, class Traits>
struct RfmObjectiveOf<T, MaxMatches, RfmArch::kStream, Traits> {
  using type = RfmStreamObjective<T, MaxMatches, Traits>;
};

constexpr int kRfmMinMatches = 8;

// The part both entries share, after the matches are in objective.m: checks, LM, output.
template <class Objective, class T>
inline RfmResult<T> rfm_lm_run(Objective& objective, bool matches_finite, const T F_init[9],
                               const RfmParams<T>& params, T F_out[9]) {
  RfmResult<T> result;
  result.matches = objective.n;
  bool finite = matches_finite && hls_isfinite(params.weight1) && hls_isfinite(params.weight2) &&
                params.weight1 > T(0) && params.weight2 > T(0);
  T largest = T(0);
CheckInit:
  for (int k = 0; k < 9; ++k) {
    finite = finite && hls_isfinite(F_init[k]);
    largest = hls_max(largest, hls_abs(F_init[k]));
  }
  if (!finite || !(largest > T(0))) {
    result.lm.status = LmStatus::kNonFiniteInput;
    return result;
  }
  objective.set_weights(params.weight1, params.weight2);

  typename Objective::State x;
  objective.init_state(F_init, x);
  result.lm = lm_solve(objective, x, params.lm);
  if (result.lm.status == LmStatus::kNonFiniteInput) return result;

  T F[9];
  objective.output(x, F);
  bool out_finite = true;
CheckOutput:
  for (int k = 0; k < 9; ++k) out_finite = out_finite && hls_isfinite(F[k]);
  if (!out_finite) {
    result.lm.status = LmStatus::kNonFiniteInput;
    return result;
  }
CopyOutput:
  for (int k = 0; k < 9; ++k) F_out[k] = F[k];
  return result;
}

// Both entries first clear F_out and refuse a match count outside [8, MaxMatches] (false, with `result`
// saying so).
template <class T, int MaxMatches>
inline bool rfm_accept_size(int n, T F_out[9], RfmResult<T>& result) {
ClearOutput:
  for (int k = 0; k < 9; ++k) F_out[k] = T(0);
  result.matches = n;
  if (n >= kRfmMinMatches && n <= MaxMatches) return true;
  result.lm.status = LmStatus::kInvalidSize;
  return false;
}

// Host and test entry: matches as rows of 4 scalars.
template <class T, int MaxMatches, RfmArch Arch, class Traits = RfmTraits<T>>
inline RfmResult<T> rfm_lm_kernel(const T matches[MaxMatches][4], int n, const T F_init[9],
                                  const RfmParams<T>& params, T F_out[9]) {
  static_assert(MaxMatches >= kRfmMinMatches, "the kernel needs room for at least 8 matches");
  using Objective = typename RfmObjectiveOf<T, MaxMatches, Arch, Traits>::type;
  RfmResult<T> refused;
  if (!rfm_accept_size<T, MaxMatches>(n, F_out, refused)) return refused;
  Objective objective;  // holds the on-chip copy of the matches
  objective.n = n;
  objective.kind = params.residual;
  const bool finite = load_match_rows<T, MaxMatches, Objective::Buffer::kBlock>(matches, n, objective.m);
  return rfm_lm_run(objective, finite, F_init, params, F_out);
}

// Entry of the hardware tops: matches packed in 512-bit words (rfm_match_buffer.hpp), one word per clock.
template <class T, int MaxMatches, RfmArch Arch, class Traits = RfmTraits<T>>
inline RfmResult<T> rfm_lm_kernel_words(const RfmMatchWord<T> words[rfm_match_words<T>(MaxMatches)], int n,
                                        const T F_init[9], const RfmParams<T>& params, T F_out[9]) {
  static_assert(MaxMatches >= kRfmMinMatches, "the kernel needs room for at least 8 matches");
  using Objective = typename RfmObjectiveOf<T, MaxMatches, Arch, Traits>::type;
  RfmResult<T> refused;
  if (!rfm_accept_size<T, MaxMatches>(n, F_out, refused)) return refused;
  Objective objective;
  // The match arrays split where they are defined (UG1399: ARRAY_PARTITION in the scope of the variable),
  // cyclically by the matches of one 512-bit word, which load_match_words writes in one clock.
  constexpr int K = RfmMatchWord<T>::kMatchesPerWord;
  (void)K;  // used by the pragmas only
#pragma HLS ARRAY_PARTITION variable=objective.m.x1 cyclic factor=K
#pragma HLS ARRAY_PARTITION variable=objective.m.y1 cyclic factor=K
#pragma HLS ARRAY_PARTITION variable=objective.m.x2 cyclic factor=K
#pragma HLS ARRAY_PARTITION variable=objective.m.y2 cyclic factor=K
  objective.n = n;
  objective.kind = params.residual;
  const bool finite = load_match_words<T, MaxMatches, Objective::Buffer::kBlock>(words, n, objective.m);
  return rfm_lm_run(objective, finite, F_init, params, F_out);
}

}  // namespace lmhls
