// Algorithm 1 (seed §3.5): V*^-1, one independent 3x3 inverse per point (V* is block diagonal).
// V*_i is symmetric positive definite (a Gram matrix plus damping), inverted by its adjugate:
//   V^-1 = adj(V) / det(V),  det expanded along the first row from the same cofactors.
// For SPD blocks the adjugate is backward stable enough here: V*_i has condition number at most that of
// the 3x3 ray geometry of point i plus damping, and a non-positive or non-finite det (a point seen by a
// degenerate ray set with no damping) is reported as kSingular instead of producing infinities.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/augment.hpp"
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

// ---------------------------------------------------------------------------------------------------
// Packed form: the inverses the tops synthesize (hls/tops/sba_vinv_*).
//
// A call takes a run of at most kVInverseTopPoints points (host/device/v_inverse_top.hpp cuts a problem into
// such runs); nothing is on chip but the pipeline:
//   v            V_i, the undamped block (point_blocks), kBlock words per point, in point order
//   vinv         out: V*_i^-1, kBlock words per point (padding lanes 0)
// The damping of line 6 happens here, on the three diagonal entries of each block as it arrives
// (damped_diagonal, augment.hpp: mu, mode and the clamp [lo, hi] as the host's augment_blocks takes them),
// so V* is never written or read back: the augmentation of the points costs no pass over memory.
// Schedule: one pipelined loop over the call's points at II = kII (float 2, double 4). A block in and a
// block out would allow kBlock, but the step streams 2 x 64 kBlock bytes per point from and to DDR3, which
// at the model's sequential efficiency takes 2.9 clocks in float and 5.7 in double, so the loop shares each
// operator as many ways as the memory leaves free (memory_paced_ii): half the DSP48 for no modeled time.

// Words of the packed streams for scalar T, and the loop's II.
template <class T>
struct VInverseWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kBlock = words_per_block(kVBlock, kLanes);  // V*_i, V*_i^-1: 1 (float), 2 (double)
  // A block in and a block out per point, paced by the memory (memory_paced_ii): 2 (float), 4 (double).
  static constexpr int kII = memory_paced_ii<Kc705Memory>(kBlock, Kintex7Fpu200<T>::kClockMHz, 2L * 64 * kBlock, 0);
};

// Points one call of the shipped inverse tops holds (their MaxPoints in hls/tops/shipped_tops.txt,
// static_assert-ed by the tops): the host and the cycle model cut a problem into runs of that many.
constexpr int kVInverseTopPoints = 262144;

// @param n            points of this call (<= MaxPoints)
// @param mu, mode, lo, hi   the LM damping (augment_blocks)
// Returns kTooLarge (nothing written) if n exceeds MaxPoints, kSingular if a damped block's determinant is
// not positive or not finite (its words are then 0, every other block's inverse is written), else kOk.
template <class T, int MaxPoints>
SbaStatus v_inverse_packed(int n, T mu, DampingMode mode, T lo, T hi, const AxiWord512<T> v_words[MaxPoints * VInverseWords<T>::kBlock],
                           AxiWord512<T> vinv[MaxPoints * VInverseWords<T>::kBlock]) {
  typedef VInverseWords<T> Wd;
  constexpr int kII = Wd::kII;  // pragma argument: a plain constexpr name (UG1399)
  (void)kII;
  if (n < 0 || n > MaxPoints) return SbaStatus::kTooLarge;
  bool ok = true;
VInversePackedPoints:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
#pragma HLS PIPELINE II=kII
    T v[kVBlock], inv[kVBlock];
#pragma HLS ARRAY_PARTITION variable=v complete
#pragma HLS ARRAY_PARTITION variable=inv complete
  VInversePackedClear:
    for (int e = 0; e < kVBlock; ++e) {
#pragma HLS UNROLL
      inv[e] = T(0);  // what a singular block's words hold
    }
    unpack_words<T, kVBlock, Wd::kBlock>(v_words + static_cast<long>(Wd::kBlock) * i, v);
  VInversePackedDamp:
    for (int d = 0; d < kPnp; ++d) {
#pragma HLS UNROLL
      v[(kPnp + 1) * d] = damped_diagonal(v[(kPnp + 1) * d], mu, mode, lo, hi);
    }
    ok = invert_spd3(v, inv) && ok;
    pack_words<T, kVBlock, Wd::kBlock>(inv, vinv + static_cast<long>(Wd::kBlock) * i);
  }
  return ok ? SbaStatus::kOk : SbaStatus::kSingular;
}

}  // namespace sba
}  // namespace lmhls
