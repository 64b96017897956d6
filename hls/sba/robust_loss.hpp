// Robust loss stages of bundle adjustment: the cost becomes 1/2 sum_o rho(s_o), s_o = |eps_o|^2, instead
// of 1/2 sum_o s_o. rho, rho' and why the Gauss-Newton correction of both losses is exactly iteratively
// reweighted least squares: hls/common/robust_loss.hpp. Here eps_o, A_o and B_o are all scaled by
// sqrt(rho'_o), and everything downstream (U, V, W, eps_a, eps_b, S, the model reduction) then uses the
// weighted blocks.
#pragma once

#include <cmath>

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/common/robust_loss.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/cost_sum.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// The Cauchy logarithm of the SBA kernels (hls/common/robust_loss.hpp).
constexpr CauchyLog kSbaCauchyLog = CauchyLog::kLog1p;

// Robust cost 1/2 sum rho(|eps_o|^2) of the errors, summed in double (cost_sum.hpp) on L lanes.
template <class T, int MaxObs, class CostFpu = Kintex7Fpu200<CostSum>>
SbaStatus robust_cost(int nnz, const T error[MaxObs * kMnp], RobustLoss kind, T scale, CostSum* cost) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<CostFpu>::kAccumulatorLanes;
  LaneAccumulator<CostSum, L> acc;
#pragma HLS ARRAY_PARTITION variable=acc.lane complete dim=0
  acc.clear();
RobustCostObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    const T s = error[2 * o] * error[2 * o] + error[2 * o + 1] * error[2 * o + 1];
    acc.add(CostSum(robust_rho<kSbaCauchyLog>(kind, s, scale)));
  }
  *cost = CostSum(0.5) * acc.sum();
  // rho grows at most like s, so this sum is below the squared one; it is checked all the same, so that a
  // finite status always means a finite cost (as in projection_error).
  return hls_isfinite(*cost) ? SbaStatus::kOk : SbaStatus::kNonFinite;
}

// IRLS weighting in place, one observation per clock: eps_o, A_o (2x9) and B_o (2x3) times sqrt(rho'_o).
template <class T, int MaxObs, int Cnp = kCnp>
SbaStatus robust_weights(int nnz, RobustLoss kind, T scale, T error[MaxObs * kMnp], T A[MaxObs * a_block(Cnp)],
                         T B[MaxObs * kBBlock]) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
RobustWeightObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    T* e = error + kMnp * o;
    const T s = e[0] * e[0] + e[1] * e[1];
    const T w = hls_sqrt(robust_weight(kind, s, scale));
    e[0] *= w;
    e[1] *= w;
  RobustWeightA:
    for (int k = 0; k < a_block(Cnp); ++k) {
#pragma HLS UNROLL
      A[a_block(Cnp) * o + k] *= w;
    }
  RobustWeightB:
    for (int k = 0; k < kBBlock; ++k) {
#pragma HLS UNROLL
      B[kBBlock * o + k] *= w;
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
