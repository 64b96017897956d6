// Algorithm 1, line 11: right-hand side of the reduced camera system, e_j = eps_a_j - sum_i Y_ij eps_b_i,
// summed over camera j's contiguous observations with L interleaved partial sums per output (the
// camera-lane schedule of lane_schedules.hpp).
// Without Y (the matrix-free solve, matrix_free_product.hpp): Y_ij eps_b_i = W_ij V*_i^-1 eps_b_i
// = A_ij^T (B_ij t_i) with t_i = V*_i^-1 eps_b_i solved once per point (v_inverse.hpp, apply_v_inverse):
// 6 + 18 multiplies from A, B and t (reduced_rhs_jacobian), where Y takes 27 once formed.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/call_runs.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// v = Y eb for one 9x3 block y (row-major) and one point's eps_b.
template <class T, int Cnp = kCnp>
inline void y_times_eps(const T y[w_block(Cnp)], const T eb[kPnp], T v[Cnp]) {
#pragma HLS INLINE
RhsRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
    v[r] = y[3 * r] * eb[0] + y[3 * r + 1] * eb[1] + y[3 * r + 2] * eb[2];
  }
}

// Y_o eps_b_i (9 values) of observation o = (i, j): the term of camera j's sum.
template <class T, int Cnp = kCnp>
struct YEpsTerm {
  const T* Y;
  const int* obs_point;
  const T* eps_b;
  void operator()(int o, T v[Cnp]) const { y_times_eps<T, Cnp>(Y + w_block(Cnp) * o, eps_b + kPnp * obs_point[o], v); }
};

// A_o^T (B_o t_i) (9 values), the same term from the Jacobian blocks and t_i = V*_i^-1 eps_b_i.
template <class T, int Cnp = kCnp>
struct JtTTerm {
  const T* A;
  const T* B;
  const int* obs_point;
  const T* t;
  void operator()(int o, T v[Cnp]) const {
    const T* a = A + a_block(Cnp) * o;
    const T* b = B + kBBlock * o;
    const T* ti = t + kPnp * obs_point[o];
    const T y0 = b[0] * ti[0] + b[1] * ti[1] + b[2] * ti[2];
    const T y1 = b[3] * ti[0] + b[4] * ti[1] + b[5] * ti[2];
  RhsJRows:
    for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
      v[r] = a[r] * y0 + a[Cnp + r] * y1;
    }
  }
};

// e_j = eps_a_j - sum over camera j's observations of term(o), cameras 0 .. m-1 (a range by offsetting
// cam_ptr, eps_a and e), on the camera-lane schedule (lane_schedules.hpp).
template <class T, int MaxCameras, int MaxObs, class Term, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs_with(int m, const int cam_ptr[MaxCameras + 1], const T eps_a[MaxCameras * Cnp],
                           const Term& term, T e[MaxCameras * Cnp]) {
  if (m < 0 || m > MaxCameras || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
RhsCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    T sum[Cnp];
    accumulate_lanes<T, Cnp, FpuStructure<Fpu>::kAccumulatorLanes>(nullptr, cam_ptr[j], cam_ptr[j + 1] - cam_ptr[j],
                                                                   term, sum);
  RhsSubtract:
    for (int r = 0; r < Cnp; ++r) e[Cnp * j + r] = eps_a[Cnp * j + r] - sum[r];
  }
  return SbaStatus::kOk;
}

template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                      const T eps_a[MaxCameras * Cnp], const T Y[MaxObs * w_block(Cnp)],
                      const T eps_b[MaxPoints * kPnp], T e[MaxCameras * Cnp]) {
  const YEpsTerm<T, Cnp> term = {Y, obs_point, eps_b};
  return reduced_rhs_with<T, MaxCameras, MaxObs, YEpsTerm<T, Cnp>, Cnp, Fpu>(m, cam_ptr, eps_a, term, e);
}

// e = eps_a - sum_i A_ij^T (B_ij t_i), t_i = V*_i^-1 eps_b_i, from the Jacobian blocks.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs_jacobian(int m, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                               const T eps_a[MaxCameras * Cnp], const T A[MaxObs * a_block(Cnp)],
                               const T B[MaxObs * kBBlock], const T t[MaxPoints * kPnp], T e[MaxCameras * Cnp]) {
  const JtTTerm<T, Cnp> term = {A, B, obs_point, t};
  return reduced_rhs_with<T, MaxCameras, MaxObs, JtTTerm<T, Cnp>, Cnp, Fpu>(m, cam_ptr, eps_a, term, e);
}

// ---------------------------------------------------------------------------------------------------
// Packed form: the right-hand side the tops synthesize (hls/tops/sba_erhs_*).
//
// A call takes a run of cameras (call_run_end over cam_ptr, at most kCameraRunCameras cameras and
// kCameraRunObs observations) and the points its observations see, renumbered 0 .. np - 1 by the host: what it needs on
// chip is the copy of its cameras' observation counts and one camera's lanes, so a problem of any size is cut
// into calls (host/device/e_rhs_top.hpp). Every stream is read in order but eps_b, gathered by observation:
//   obs_count    per camera, its number of observations (32 bits), read once by the size check into an
//                on-chip copy
//   obs_point    per observation (CCS order), its point in the call (32 bits)
//   y            Y_ij, kBlock words per observation (CCS order)
//   eps_b        eps_b_i, one word per point of the call, gathered by observation
//   eps_a        eps_a_j, kCamera words per camera
//   e            out: e_j, kCamera words per camera (padding lanes 0)
// Schedule: per camera, the camera-lane schedule of lane_schedules.hpp as one pipelined loop over its
// observations at II = kTermII (float 4, double 8: a Y block's words over one bundle, kBlock, would allow
// 2 and 4, but per observation DDR3 needs 5.8 clocks in float and 8.7 in double for the Y block, the point
// index and the eps_b gather, so the loop shares its operators as many ways as the memory leaves free,
// memory_paced_ii) into the FpuStructure lanes the template uses (so the sums are the template's to the bit), rotating through
// registers so that no lane is chosen at run time on the adders' feedback path, then one pipelined
// loop over e_j's words at II = kStoreII: fold each entry's lanes, subtract it from eps_a_j, store.

// Words of the packed streams for scalar T, and the observation loop's II.
template <class T>
struct ERhsWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kBlock = words_per_block(kWBlock, kLanes);   // Y_ij: 2 (float), 4 (double)
  static constexpr int kCamera = words_per_block(kCnp, kLanes);     // eps_a_j, e_j: 1, 2
  static constexpr int kPoint = words_per_block(kPnp, kLanes);      // eps_b_i: 1
  static constexpr int kTermII = memory_paced_ii<Kc705Memory>(kBlock, Kintex7Fpu200<T>::kClockMHz, 64L * kBlock + 4,
                                                              gather_bytes<Kc705Memory>(1, 64L * kPoint));
  // The store folds and stores a word of e_j per trip: the entries of one word, each an adder tree and a
  // subtraction, shared as many ways by a trip of that many clocks (a camera's 1 or 2 stores are few
  // beside its observations).
  static constexpr int kStoreII = kCnp < kLanes ? kCnp : kLanes;
};

// @param m            cameras of this call (<= MaxCameras)
// @param np           points of this call (eps_b holds np words); every observation's point must be below it
// Returns kTooLarge (nothing written) if m, np or the counts' sum exceeds its maximum, kBadLayout (e
// undefined) if an observation names a point outside np (the access is clamped, never outside the arrays).
template <class T, int MaxCameras, int MaxObs, int MaxPoints, class Fpu = Kintex7Fpu200<T>>
SbaStatus reduced_rhs_packed(int m, int np, const int obs_count[MaxCameras], const int obs_point[MaxObs],
                             const AxiWord512<T> y[MaxObs * ERhsWords<T>::kBlock],
                             const AxiWord512<T> eps_b[MaxPoints * ERhsWords<T>::kPoint],
                             const AxiWord512<T> eps_a[MaxCameras * ERhsWords<T>::kCamera],
                             AxiWord512<T> e[MaxCameras * ERhsWords<T>::kCamera]) {
  typedef ERhsWords<T> Wd;
  static_assert(Wd::kPoint == 1, "eps_b_i fits one word");
  constexpr int kLanes = Wd::kLanes;
  constexpr int kTermII = Wd::kTermII;  // pragma arguments: plain constexpr names (UG1399)
  constexpr int kStoreII = Wd::kStoreII;
  constexpr int kAvgObs = MaxObs / MaxCameras;
  (void)kTermII;  // used by pragmas only
  (void)kStoreII;
  (void)kAvgObs;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  if (m < 0 || m > MaxCameras || np < 0 || np > MaxPoints) return SbaStatus::kTooLarge;
  // Sizes first, so that nothing is written when one is out of range: one count per clock into the
  // on-chip copy.
  int counts[MaxCameras];
  if (!load_call_counts<MaxCameras, MaxObs>(obs_count, m, counts)) return SbaStatus::kTooLarge;
  bool bad = false;
  int base = 0;
ERhsPackedCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
    T acc[L][kCnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    clear_lanes<T, kCnp, L>(acc);
    int lane = 0;
  ERhsPackedObs:
    for (int t = 0; t < counts[j]; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096 avg=kAvgObs
#pragma HLS PIPELINE II=kTermII
      const int o = base + t;
      const int i = obs_point[o];
      const bool ok = i >= 0 && i < np;
      bad = bad || !ok;
      T yb[kWBlock], eb[kPnp], v[kCnp];
#pragma HLS ARRAY_PARTITION variable=yb complete
#pragma HLS ARRAY_PARTITION variable=eb complete
      unpack_words<T, kWBlock, Wd::kBlock>(y + static_cast<long>(Wd::kBlock) * o, yb);
      unpack_words<T, kPnp, 1>(eps_b + (ok ? i : 0), eb);
      y_times_eps(yb, eb, v);
      add_to_rotating_lanes<T, kCnp, L>(acc, v);
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
  ERhsPackedStore:
    for (int q = 0; q < Wd::kCamera; ++q) {
#pragma HLS PIPELINE II=kStoreII
      const AxiWord512<T> a = eps_a[static_cast<long>(Wd::kCamera) * j + q];
      AxiWord512<T> word;
    ERhsPackedStoreLanes:
      for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
        const int r = q * kLanes + l;
        word.v[l] = r < kCnp ? a.v[l] - fold_rotating_lane_entry<T, kCnp, L>(acc, lane, r) : T(0);
      }
      e[static_cast<long>(Wd::kCamera) * j + q] = word;
    }
    base += counts[j];
  }
  return bad ? SbaStatus::kBadLayout : SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
