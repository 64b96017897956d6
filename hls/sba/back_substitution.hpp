// Algorithm 1, line 13: the point steps once the camera steps are known,
//   delta_b_i = V*_i^-1 (eps_b_i - sum_j W_ij^T delta_a_j),
// summed over point i's observation list (the transpose of the CCS) with the point-group schedule of
// lane_schedules.hpp: lane l of a group accumulates point g + l, a term every L clocks. The term W_ij^T delta_a_j
// is read from W (WtDeltaTerm) or, where W is never formed (the matrix-free solve), from the Jacobian blocks
// as B_ij^T (A_ij delta_a_j) (JtDeltaTerm, 18 + 6 multiplies).
#pragma once

#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/call_runs.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// v = W^T da for one 9x3 block w (row-major) and one camera step da: row by row of W (its storage order),
// the three sums side by side, so each v[c] is the same chain in r as a column-by-column loop while the
// loads run along memory and the three chains interleave.
template <class T, int Cnp = kCnp>
inline void w_transpose_times(const T w[w_block(Cnp)], const T da[Cnp], T v[kPnp]) {
#pragma HLS INLINE
  T s0 = T(0), s1 = T(0), s2 = T(0);
BackSubRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
    s0 += w[kPnp * r] * da[r];
    s1 += w[kPnp * r + 1] * da[r];
    s2 += w[kPnp * r + 2] * da[r];
  }
  v[0] = s0;
  v[1] = s1;
  v[2] = s2;
}

// W_ij^T delta_a_j (3 values) of observation o = (i, j): the term of the point sum.
template <class T, int Cnp = kCnp>
struct WtDeltaTerm {
  const T* W;
  const int* obs_camera;
  const T* delta_a;
  void operator()(int o, T v[kPnp]) const { w_transpose_times<T, Cnp>(W + w_block(Cnp) * o, delta_a + Cnp * obs_camera[o], v); }
};

// B_ij^T (A_ij delta_a_j) of observation o = (i, j): the same term from the Jacobian blocks, A_o at
// A + a_stride o and B_o at B + b_stride o (camera order: 18 and 6; point order, A then B in one block:
// kJBlock for both), camera[o] the camera of o.
template <class T, int Cnp = kCnp>
struct JtDeltaTerm {
  const T* A;
  const T* B;
  int a_stride, b_stride;
  const int* camera;
  const T* delta_a;
  void operator()(int o, T v[kPnp]) const {
    const T* a = A + a_stride * o;
    const T* b = B + b_stride * o;
    wt_times<T, Cnp>(a, b, delta_a + Cnp * camera[o], v);
  }
};

// delta_b for points 0 .. n-1 (a range by offsetting point_ptr, Vinv, eps_b and delta_b) with the term
// W_ij^T delta_a_j of `term` (WtDeltaTerm or JtDeltaTerm).
template <class T, int MaxPoints, int MaxObs, class Term, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_with(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                                 const Term& term, const T Vinv[MaxPoints * kVBlock], const T eps_b[MaxPoints * kPnp],
                                 T delta_b[MaxPoints * kPnp]) {
  if (n < 0 || n > MaxPoints || point_ptr[n] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
BackSubPointGroups:
  for (int g = 0; g < n; g += L) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxPoints
    T acc[L][kPnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    accumulate_point_group<T, kPnp, L>(g, n, point_ptr, point_obs, term, acc);
  BackSubGroupSolve:
    for (int l = 0; l < L; ++l) {
#pragma HLS PIPELINE II=1
      if (g + l < n) {
        const int i = g + l;
        T rhs[kPnp];
      BackSubRhs:
        for (int c = 0; c < kPnp; ++c) rhs[c] = eps_b[kPnp * i + c] - acc[l][c];
        const T* vi = Vinv + kVBlock * i;
      BackSubSolve:
        for (int r = 0; r < kPnp; ++r) {
          delta_b[kPnp * i + r] = vi[3 * r] * rhs[0] + vi[3 * r + 1] * rhs[1] + vi[3 * r + 2] * rhs[2];
        }
      }
    }
  }
  return SbaStatus::kOk;
}

template <class T, int MaxPoints, int MaxCameras, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                            const int obs_camera[MaxObs], const T W[MaxObs * w_block(Cnp)],
                            const T Vinv[MaxPoints * kVBlock], const T eps_b[MaxPoints * kPnp],
                            const T delta_a[MaxCameras * Cnp], T delta_b[MaxPoints * kPnp]) {
  const WtDeltaTerm<T, Cnp> term = {W, obs_camera, delta_a};
  return back_substitution_with<T, MaxPoints, MaxObs, WtDeltaTerm<T, Cnp>, Fpu>(n, point_ptr, point_obs, term, Vinv, eps_b,
                                                                          delta_b);
}

// The same from the Jacobian blocks (W never formed), in camera order.
template <class T, int MaxPoints, int MaxCameras, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_jacobian(int n, const int point_ptr[MaxPoints + 1], const int point_obs[MaxObs],
                                     const int obs_camera[MaxObs], const T A[MaxObs * a_block(Cnp)],
                                     const T B[MaxObs * kBBlock], const T Vinv[MaxPoints * kVBlock],
                                     const T eps_b[MaxPoints * kPnp], const T delta_a[MaxCameras * Cnp],
                                     T delta_b[MaxPoints * kPnp]) {
  const JtDeltaTerm<T, Cnp> term = {A, B, a_block(Cnp), kBBlock, obs_camera, delta_a};
  return back_substitution_with<T, MaxPoints, MaxObs, JtDeltaTerm<T, Cnp>, Fpu>(n, point_ptr, point_obs, term, Vinv, eps_b,
                                                                          delta_b);
}

// The same from A and B in point order (matrix_free_point_order's ABp; point_cam the camera of each
// position): every point's blocks are contiguous, so they stream.
template <class T, int MaxPoints, int MaxCameras, int MaxObs, int Cnp = kCnp, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_point_order(int n, const int point_ptr[MaxPoints + 1], const int point_cam[MaxObs],
                                        const T ABp[MaxObs * j_block(Cnp)], const T Vinv[MaxPoints * kVBlock],
                                        const T eps_b[MaxPoints * kPnp], const T delta_a[MaxCameras * Cnp],
                                        T delta_b[MaxPoints * kPnp]) {
  const JtDeltaTerm<T, Cnp> term = {ABp, ABp + a_block(Cnp), j_block(Cnp), j_block(Cnp), point_cam, delta_a};
  return back_substitution_with<T, MaxPoints, MaxObs, JtDeltaTerm<T, Cnp>, Fpu>(n, point_ptr, nullptr, term, Vinv, eps_b,
                                                                          delta_b);
}

// ---------------------------------------------------------------------------------------------------
// Packed form: the back substitution the tops synthesize (hls/tops/sba_backsub_*).
//
// A call takes a run of points; what it needs on chip is one group of points (their V*^-1 and eps_b, the
// lanes' partial sums) and the copy of the points' term counts, so a problem of any size is cut into calls
// of at most MaxPoints points and MaxTerms terms (host/device/back_sub_top.hpp). Every stream is read in
// order except W and delta_a, which the terms name and which are gathered, one burst per term each:
//   term_count   per point, its number of terms (32 bits), read once by the size check into an on-chip copy
//   point_words  V*^-1_i (9) then eps_b_i (3), BackSubWords<T>::kPoint words per point, in point order
//   terms        BackSubTerm records (64 bits) in the order the term loop visits them (below)
//   w            W_ij, kBlock words per block, gathered by term
//   delta_a      delta_a_j, kCamera words per camera, gathered by term
//   delta_b      out: delta_b_i, one word per point (padding lanes 0)
// Schedule: the point-group schedule of lane_schedules.hpp run as ONE pipelined loop over the call, so the
// pipeline (whose depth holds two AXI latencies: the record, then the blocks it names) fills once per call,
// not once per group. A term moves kBlock words over the W bundle, which carries one word per clock, so a
// trip takes at least max(kBlock, kCamera) clocks (float 2, double 4); per term DDR3 needs 8.7 clocks in
// float and 17.3 in double for the record and the W and delta_a gathers, so the trip takes II = kTermII
// (float 8, double 16: memory_paced_ii, the operators shared as many ways as the memory leaves free), and
// L = back_sub_lanes lanes
// keep the adder busy (a lane's next term comes L II >= La clocks later). Group g (points g .. g + L - 1)
// takes L x K_g trips, K_g its longest list (at least 1): trip k L + l serves point g + l, reading its
// words at k = 0, adding its term k when it has one (else the lane idles), and solving and storing it at
// its last term. The lanes' state (a point's V*^-1, eps_b and partial sum) rotates through registers by one
// place per trip, so lane l is at the front on its trips (a group takes a multiple of L trips) and no
// index into it is chosen at run time. The records are laid out in that visiting order
// (pack_back_sub_terms), so they are read as one sequential stream.

// One term: the W block w (W_ij of the point and camera j) and the camera j whose delta_a it multiplies.
struct BackSubTerm {
  int w;
  int camera;
};

// Words of the packed streams for scalar T, and the term loop's II.
template <class T>
struct BackSubWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kBlock = words_per_block(kWBlock, kLanes);          // W_ij: 2 (float), 4 (double)
  static constexpr int kCamera = words_per_block(kCnp, kLanes);            // delta_a_j: 1, 2
  static constexpr int kPoint = words_per_block(kVBlock + kPnp, kLanes);   // V*^-1_i and eps_b_i: 1, 2
  static constexpr int kOut = words_per_block(kPnp, kLanes);               // delta_b_i: 1
  static constexpr int kTermII =
      memory_paced_ii<Kc705Memory>(kBlock > kCamera ? kBlock : kCamera, Kintex7Fpu200<T>::kClockMHz,
                                   static_cast<long>(sizeof(BackSubTerm)),
                                   gather_bytes<Kc705Memory>(1, 64L * kBlock) + gather_bytes<Kc705Memory>(1, 64L * kCamera));
};

// Points per group of the packed form (the lanes of its term loop).
template <class T, class Fpu>
constexpr int back_sub_lanes() {
  return lanes_at_ii<Fpu, BackSubWords<T>::kTermII>();
}


// The term records of points first .. first + n - 1 of the flat layout (point_ptr, point_obs, obs_camera of
// sba_layout.hpp; W block = observation index) in the visiting order of the packed form with `lanes` lanes,
// and each point's count. Host-side helper (testbenches, host drivers); returns the number of records.
inline long pack_back_sub_terms(int first, int n, int lanes, const int point_ptr[], const int point_obs[],
                                const int obs_camera[], int term_count[], BackSubTerm terms[]) {
  return visit_point_groups(first, n, lanes, point_ptr, point_obs, term_count, [&](long t, int o) {
    terms[t].w = o;
    terms[t].camera = obs_camera[o];
  });
}

// @param n            points of this call (<= MaxPoints)
// @param m            cameras delta_a holds (<= MaxCameras); every term's camera must be below it
// Returns kTooLarge (nothing written) if n or m exceeds its maximum or the counts more than MaxTerms terms,
// kBadLayout (delta_b undefined) if a term names a W block outside MaxObs or a camera outside m (the access
// is clamped, never outside the arrays).
template <class T, int MaxPoints, int MaxTerms, int MaxObs, int MaxCameras, class Fpu = Kintex7Fpu200<T>>
SbaStatus back_substitution_packed(int n, int m, const int term_count[MaxPoints], const BackSubTerm terms[MaxTerms],
                                   const AxiWord512<T> point_words[MaxPoints * BackSubWords<T>::kPoint],
                                   const AxiWord512<T> w[MaxObs * BackSubWords<T>::kBlock],
                                   const AxiWord512<T> delta_a[MaxCameras * BackSubWords<T>::kCamera],
                                   AxiWord512<T> delta_b[MaxPoints * BackSubWords<T>::kOut]) {
  typedef BackSubWords<T> Wd;
  static_assert(Wd::kOut == 1, "delta_b_i fits one word");
  constexpr int kLanes = Wd::kLanes;
  constexpr int kTermII = Wd::kTermII;  // pragma arguments: plain constexpr names (UG1399)
  constexpr int kPointWords = Wd::kPoint;
  constexpr int L = back_sub_lanes<T, Fpu>();
  constexpr int kAvgTrips = 8 * MaxPoints;  // pragma arguments: plain constexpr names (UG1399)
  (void)kTermII;    // used by pragmas only
  (void)kAvgTrips;
  if (n < 0 || n > MaxPoints || m < 0 || m > MaxCameras) return SbaStatus::kTooLarge;
  // Sizes first, so that nothing is written when one is out of range: one count per clock into the
  // on-chip copy, each group's longest list (K_g) and the call's trips on the way.
  int counts[MaxPoints];
  int group_trips[(MaxPoints + L - 1) / L];
  long trips = 0;
  if (!load_point_group_counts<MaxPoints, MaxTerms, L>(term_count, n, counts, group_trips, trips)) {
    return SbaStatus::kTooLarge;
  }
  T pin[L][kVBlock + kPnp];
#pragma HLS ARRAY_PARTITION variable=pin complete dim=0
  T acc[L][kPnp];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  clear_lanes<T, kPnp, L>(acc);
  clear_lanes<T, kVBlock + kPnp, L>(pin);
  bool bad = false;
  int t = 0;
  PointGroupTrip at = {0, 0, 0, n > 0 ? group_trips[0] : 0};
BackSubPackedTrips:
  for (long trip = 0; trip < trips; ++trip) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kAvgTrips
#pragma HLS PIPELINE II=kTermII
    const int i = at.g + at.l;
    const bool live = i < n;
    const int len = live ? counts[i] : 0;
    // Lane l's state is at the front of the rotating lanes (below) on its trip: its V*^-1 and eps_b, read at
    // its first trip, and its partial sum.
    T front[kVBlock + kPnp];
  BackSubPackedFront:
    for (int e = 0; e < kVBlock + kPnp; ++e) {
#pragma HLS UNROLL
      front[e] = pin[0][e];
    }
    if (live && at.k == 0) unpack_words<T, kVBlock + kPnp, kPointWords>(point_words + static_cast<long>(kPointWords) * i, front);
    T v[kPnp] = {T(0), T(0), T(0)};
    const bool has_term = at.k < len;
    if (has_term) {
      const BackSubTerm tm = terms[t];
      ++t;
      const bool w_ok = tm.w >= 0 && tm.w < MaxObs;
      const bool cam_ok = tm.camera >= 0 && tm.camera < m;
      bad = bad || !w_ok || !cam_ok;
      T wb[kWBlock], da[kCnp];
#pragma HLS ARRAY_PARTITION variable=wb complete
#pragma HLS ARRAY_PARTITION variable=da complete
      unpack_words<T, kWBlock, Wd::kBlock>(w + static_cast<long>(Wd::kBlock) * (w_ok ? tm.w : 0), wb);
      unpack_words<T, kCnp, Wd::kCamera>(delta_a + static_cast<long>(Wd::kCamera) * (cam_ok ? tm.camera : 0), da);
      w_transpose_times(wb, da, v);
    }
    T sum[kPnp];
  BackSubPackedAdd:
    for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
      sum[c] = has_term ? acc[0][c] + v[c] : acc[0][c];
    }
    const bool last = live && at.k == (len > 0 ? len - 1 : 0);
    if (last) {
      T rhs[kPnp];
    BackSubPackedRhs:
      for (int c = 0; c < kPnp; ++c) rhs[c] = front[kVBlock + c] - sum[c];
      AxiWord512<T> word;
    BackSubPackedOut:
      for (int e = 0; e < kLanes; ++e) {
#pragma HLS UNROLL
        word.v[e] = T(0);
      }
    BackSubPackedRows:
      for (int r = 0; r < kPnp; ++r) {
#pragma HLS UNROLL
        word.v[r] = front[3 * r] * rhs[0] + front[3 * r + 1] * rhs[1] + front[3 * r + 2] * rhs[2];
      }
      delta_b[i] = word;
    }
    // Rotate: the front's new state to the back (its sum 0 after its point's last term), every lane one
    // place forward, every index a constant (static-lane accumulation: no lane chosen at run time on the
    // adder's feedback path).
    rotate_point_lanes<T, kVBlock + kPnp, L>(pin, front, false);
    rotate_point_lanes<T, kPnp, L>(acc, sum, last);
    next_point_group_trip(at, L, n, group_trips);
  }
  return bad ? SbaStatus::kBadLayout : SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
