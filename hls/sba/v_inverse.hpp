// Algorithm 1 (seed §3.5): V*^-1, one independent 3x3 inverse per point (V* is block diagonal).
// V*_i is symmetric positive definite (a Gram matrix plus damping), inverted by its adjugate:
//   V^-1 = adj(V) / det(V),  det expanded along the first row from the same cofactors.
// For SPD blocks the adjugate is backward stable enough here: V*_i has condition number at most that of
// the 3x3 ray geometry of point i plus damping, and a non-positive or non-finite det (a point seen by a
// degenerate ray set with no damping) is reported as kSingular instead of producing infinities.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

template <class T>
inline bool invert_spd3(const T v[kVBlock], T inv[kVBlock]) {
  const T c00 = v[4] * v[8] - v[5] * v[7];
  const T c01 = v[5] * v[6] - v[3] * v[8];
  const T c02 = v[3] * v[7] - v[4] * v[6];
  const T det = v[0] * c00 + v[1] * c01 + v[2] * c02;
  if (!(det > T(0)) || !hls_isfinite(det)) return false;
  const T id = T(1) / det;
  inv[0] = c00 * id;
  inv[1] = (v[2] * v[7] - v[1] * v[8]) * id;
  inv[2] = (v[1] * v[5] - v[2] * v[4]) * id;
  inv[3] = c01 * id;
  inv[4] = (v[0] * v[8] - v[2] * v[6]) * id;
  inv[5] = (v[2] * v[3] - v[0] * v[5]) * id;
  inv[6] = c02 * id;
  inv[7] = (v[1] * v[6] - v[0] * v[7]) * id;
  inv[8] = (v[0] * v[4] - v[1] * v[3]) * id;
  return true;
}

template <class T, int MaxPoints>
SbaStatus v_inverse(int n, const T Vstar[MaxPoints * kVBlock], T Vinv[MaxPoints * kVBlock]) {
  if (n < 0 || n > MaxPoints) return SbaStatus::kTooLarge;
  bool ok = true;
VInversePoints:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
#pragma HLS PIPELINE II=1
    ok = invert_spd3(Vstar + kVBlock * i, Vinv + kVBlock * i) && ok;
  }
  return ok ? SbaStatus::kOk : SbaStatus::kSingular;
}

// t_i = V*_i^-1 x_i (3 per point) for points 0 .. n-1 (a range by offsetting all three arrays): the point
// solve of the right-hand side that reduced_rhs_jacobian then reads, one point per clock.
template <class T, int MaxPoints>
inline void apply_v_inverse(int n, const T Vinv[MaxPoints * kVBlock], const T x[MaxPoints * kPnp],
                            T t[MaxPoints * kPnp]) {
ApplyVInverse:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
#pragma HLS PIPELINE II=1
    const T* vi = Vinv + kVBlock * i;
    const T* xi = x + kPnp * i;
  ApplyVInverseRows:
    for (int r = 0; r < kPnp; ++r) {
#pragma HLS UNROLL
      t[kPnp * i + r] = vi[kPnp * r] * xi[0] + vi[kPnp * r + 1] * xi[1] + vi[kPnp * r + 2] * xi[2];
    }
  }
}

}  // namespace sba
}  // namespace lmhls
