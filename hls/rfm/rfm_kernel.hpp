// Entry point of the RFM kernel: refine a fundamental matrix from n matches with the LM core.
//
// @tparam T           float or double
// @tparam MaxMatches  maximum number of matches (on-chip storage); runtime 8 <= n <= MaxMatches
// @tparam Arch        RfmArch::kSeed or RfmArch::kStream (hardware structure differs)
// @tparam Traits      RfmTraits<T, Fpu>: FPU table, accumulator lanes, II of the loops over matches
//
// matches[i] = (x1, y1, x2, y2) in normalised coordinates (see RfmParams for pixel weights);
// F_init row-major with m2^T F m1 = 0. F_out receives the refined rank-2 F (row-major, any scale), or
// zeros when the status is kInvalidSize / kNonFiniteInput: the kernel never returns a non-finite F.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/rfm/rfm_traits.hpp"
#include "hls/lm/lm_core.hpp"
#include "hls/rfm/rfm_objective_seed.hpp"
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

template <class T, int MaxMatches, RfmArch Arch, class Traits = RfmTraits<T>>
inline RfmResult<T> rfm_lm_kernel(const T matches[MaxMatches][4], int n, const T F_init[9],
                                  const RfmParams<T>& params, T F_out[9]) {
  static_assert(MaxMatches >= kRfmMinMatches, "the kernel needs room for at least 8 matches");
  using Objective = typename RfmObjectiveOf<T, MaxMatches, Arch, Traits>::type;
  RfmResult<T> result;
  result.matches = n;
ClearOutput:
  for (int k = 0; k < 9; ++k) F_out[k] = T(0);
  if (n < kRfmMinMatches || n > MaxMatches) {
    result.lm.status = LmStatus::kInvalidSize;
    return result;
  }

  Objective objective;  // holds the on-chip copy of the matches
  objective.n = n;
  objective.kind = params.residual;
  objective.w1 = params.weight1;
  objective.w2 = params.weight2;
  bool finite = hls_isfinite(params.weight1) && hls_isfinite(params.weight2) && params.weight1 > T(0) &&
                params.weight2 > T(0);
LoadMatches:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=MaxMatches
#pragma HLS PIPELINE II=1
  LoadMatchCoordinates:
    for (int c = 0; c < 4; ++c) {
      objective.m[i][c] = matches[i][c];
      finite = finite && hls_isfinite(matches[i][c]);
    }
  }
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

}  // namespace lmhls
