// Robust loss for bundle adjustment: the cost becomes 1/2 sum_o rho(s_o), s_o = |eps_o|^2, instead of
// 1/2 sum_o s_o, so gross outliers (mismatched features) stop dominating the fit. As Ceres's BAL example
// (bundle_adjuster.cc, --robustify: HuberLoss) and Ceres's loss functions define them, with scale a:
//   Huber:  rho(s) = s                 for s <= a^2,   2 a sqrt(s) - a^2  otherwise
//   Cauchy: rho(s) = a^2 log(1 + s / a^2)
// Gauss-Newton on the robust cost (Triggs et al., "Bundle Adjustment -- a Modern Synthesis", §4.3; Ceres's
// Corrector) replaces eps_o by sqrt(rho'_o) (1 - alpha_o)^-1 eps_o and J_o by sqrt(rho'_o) (I - alpha_o
// eps_o eps_o^T / s_o) J_o, alpha_o = 1 - sqrt(1 + 2 s_o rho''_o / rho'_o), applied only where rho''_o > 0
// (Ceres clamps alpha to 0 where rho'' <= 0, where the full correction could make the model indefinite).
// Both losses here have rho'' <= 0 everywhere (Huber: 0 inside, -a / (2 s^1.5) outside; Cauchy:
// -rho'^2 / a^2), so the correction is exactly iteratively reweighted least squares: eps_o, A_o and B_o
// are all scaled by sqrt(rho'_o), Huber rho' = min(1, a / sqrt(s)), Cauchy rho' = 1 / (1 + s / a^2).
// Everything downstream (U, V, W, eps_a, eps_b, S, the model reduction) then uses the weighted blocks.
#pragma once

#include <cmath>

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

enum class LossKind : int { kSquared = 0, kHuber = 1, kCauchy = 2 };

template <class T>
inline T sba_log1p(const T& x) {
  using std::log1p;
  return log1p(x);
}

// rho(s) and rho'(s) for scale a (a2 = a^2).
template <class T>
inline void loss_value(LossKind kind, T s, T a, T a2, T* rho, T* rho1) {
  if (kind == LossKind::kHuber) {
    if (s <= a2) {
      *rho = s;
      *rho1 = T(1);
    } else {
      const T r = hls_sqrt(s);
      *rho = T(2) * a * r - a2;
      *rho1 = a / r;
    }
  } else if (kind == LossKind::kCauchy) {
    const T u = s / a2;
    *rho = a2 * sba_log1p(u);
    *rho1 = T(1) / (T(1) + u);
  } else {
    *rho = s;
    *rho1 = T(1);
  }
}

// Robust cost 1/2 sum rho(|eps_o|^2) of the errors, on L lanes.
template <class T, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus robust_cost(int nnz, const T error[MaxObs * kMnp], LossKind kind, T scale, T* cost) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  LaneAccumulator<T, L> acc;
  acc.clear();
  const T a2 = scale * scale;
RobustCostObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    const T s = error[2 * o] * error[2 * o] + error[2 * o + 1] * error[2 * o + 1];
    T rho, rho1;
    loss_value(kind, s, scale, a2, &rho, &rho1);
    acc.add(rho);
  }
  *cost = T(0.5) * acc.sum();
  // rho grows at most like s, so this sum is below the squared one; it is checked all the same, so that a
  // finite status always means a finite cost (as in projection_error).
  return hls_isfinite(*cost) ? SbaStatus::kOk : SbaStatus::kNonFinite;
}

// IRLS weighting in place, one observation per clock: eps_o, A_o (2x9) and B_o (2x3) times sqrt(rho'_o).
template <class T, int MaxObs>
SbaStatus robust_weights(int nnz, LossKind kind, T scale, T error[MaxObs * kMnp], T A[MaxObs * kABlock],
                         T B[MaxObs * kBBlock]) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
  const T a2 = scale * scale;
RobustWeightObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    T* e = error + kMnp * o;
    const T s = e[0] * e[0] + e[1] * e[1];
    T rho, rho1;
    loss_value(kind, s, scale, a2, &rho, &rho1);
    const T w = hls_sqrt(rho1);
    e[0] *= w;
    e[1] *= w;
  RobustWeightA:
    for (int k = 0; k < kABlock; ++k) {
#pragma HLS UNROLL
      A[kABlock * o + k] *= w;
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
