// Algorithm 1, line 6: U*_j and V*_i, the blocks of J^T J with the LM damping added to their diagonals.
//   additive (seed):          X*_dd = X_dd + mu
//   diagonal (Marquardt, the scaling Ceres uses): X*_dd = X_dd + mu * clamp(X_dd, lo, hi)
// The diagonal form makes the step invariant to rescaling a parameter (f ~ 1e2..1e3 next to k2 ~ 1e-7 in
// BAL). The clamp keeps a parameter that no residual sees (X_dd = 0) damped. The undamped blocks are kept
// so a rejected step can be retried with a new mu without recomputing J^T J.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// count blocks of N x N (row-major) from `in` to `out`, damped.
template <class T, int MaxBlocks, int N>
SbaStatus augment_blocks(int count, const T in[MaxBlocks * N * N], T mu, DampingMode mode, T lo, T hi,
                         T out[MaxBlocks * N * N]) {
  if (count < 0 || count > MaxBlocks) return SbaStatus::kTooLarge;
AugmentBlocks:
  for (int b = 0; b < count; ++b) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxBlocks
#pragma HLS PIPELINE II=1
    const T* x = in + N * N * b;
    T* y = out + N * N * b;
  AugmentCopy:
    for (int e = 0; e < N * N; ++e) {
#pragma HLS UNROLL
      y[e] = x[e];
    }
  AugmentDiagonal:
    for (int d = 0; d < N; ++d) {
#pragma HLS UNROLL
      const T xd = x[(N + 1) * d];
      y[(N + 1) * d] = xd + (mode == DampingMode::kAdditive ? mu : mu * hls_min(hls_max(xd, lo), hi));
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
