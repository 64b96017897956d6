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

// The damping of one LM step as the host hands it to the tops that apply it (mu, mode, clamp [lo, hi]).
template <class T>
struct Damping {
  T mu;
  DampingMode mode;
  T lo, hi;
};

// One damped diagonal entry, X*_dd from X_dd: the formula of both modes above, in one place for the host
// path (augment_blocks) and the tops that damp the blocks they read (v_inverse_packed damps V, the packed
// S-tile engine U; the augmentation has no top of its own and no pass over memory of its own). Its
// multiplier and adder are bound to the fabric (BIND_OP impl=fabric, an implementation UG1399 lists for
// fmul/dmul/fadd/dadd): the tops use them a few times per block (3 per point, 9 per camera row) where the
// datapaths' DSP48 are all spoken for (the double design leaves 3 of the KC705's 840), so they take no
// DSP48 of the part's budget. Their LUTs, like every top's, are not modeled.
inline float damped_diagonal(float xd, float mu, DampingMode mode, float lo, float hi) {
#pragma HLS INLINE
  const float shift = mode == DampingMode::kAdditive ? mu : mu * hls_min(hls_max(xd, lo), hi);
#pragma HLS BIND_OP variable=shift op=fmul impl=fabric
  const float damped = xd + shift;
#pragma HLS BIND_OP variable=damped op=fadd impl=fabric
  return damped;
}
inline double damped_diagonal(double xd, double mu, DampingMode mode, double lo, double hi) {
#pragma HLS INLINE
  const double shift = mode == DampingMode::kAdditive ? mu : mu * hls_min(hls_max(xd, lo), hi);
#pragma HLS BIND_OP variable=shift op=dmul impl=fabric
  const double damped = xd + shift;
#pragma HLS BIND_OP variable=damped op=dadd impl=fabric
  return damped;
}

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
      y[(N + 1) * d] = damped_diagonal(x[(N + 1) * d], mu, mode, lo, hi);
    }
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
