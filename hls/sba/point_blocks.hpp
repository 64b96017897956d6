// Algorithm 1, lines 4-5, by point (seed §3.4): V_i = sum_j B_ij^T B_ij (3x3) and eps_b_i = sum_j
// B_ij^T eps_ij (3) over point i's observations (compute_v and compute_eps_b are the flat kernels).
//
// Packed form: the point-blocks tops (hls/tops/sba_ptblocks_*). The camera blocks (camera_blocks.hpp) form
// each observation's point terms, the upper triangle of B^T B and B^T eps, in a loop the memory paces, where
// their multipliers cost no time; here they are only added, so the loop holds adders alone. A call takes a
// run of points (call_run_end over point_ptr with kPointRunPoints and kPointRunTerms, the back
// substitution's runs); on chip are the call's term counts and group lengths and one group's lanes:
//   term_count   per point, its number of observations (32 bits), read once into an on-chip copy
//   terms        per term, in the loop's visiting order (pack_point_block_terms), the index of its point
//                term (32 bits)
//   pt           point terms, kTerm words per observation, gathered by term
//   v            out: V_i, all 9 entries row-major, kV words per point
//   eps_b        out: eps_b_i, one word per point
// Schedule: the point-group schedule of lane_schedules.hpp as ONE pipelined loop over the call (as the back
// substitution runs it), L = point_block_lanes lanes of points g .. g + L - 1 rotating through registers
// (no lane chosen at run time on the adders' feedback path); trip k L + l adds point g + l's term k when
// it has one and stores the point at its last. Each point's sum is taken in its list's order from 0, as
// compute_v's and compute_eps_b's are, so V and eps_b are theirs to the bit. A trip gathers kTerm words
// (float 1, double 2) and reads a record; DDR3 needs 2.9 clocks in float and 5.8 in double for them, so
// the trip takes II = kTermII (memory_paced_ii): 2 in float, 4 in double.
#pragma once

#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/call_runs.hpp"
#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// Words of the packed streams for scalar T, and the trip loop's II.
template <class T>
struct PointBlocksWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kTerm = words_per_block(kPointTermScalars, kLanes);  // point terms: 1 (float), 2 (double)
  static constexpr int kV = words_per_block(kVBlock, kLanes);               // V_i: 1, 2
  static constexpr int kOut = words_per_block(kPnp, kLanes);                // eps_b_i: 1
  static constexpr int kTermII = memory_paced_ii<Kc705Memory>(kTerm, Kintex7Fpu200<T>::kClockMHz, 4,
                                                              gather_bytes<Kc705Memory>(1, 64L * kTerm));
};

// Points per group of the packed form (the lanes of its trip loop).
template <class T, class Fpu>
constexpr int point_block_lanes() {
  return lanes_at_ii<Fpu, PointBlocksWords<T>::kTermII>();
}

// The term records of points first .. first + n - 1 of the flat layout (point_ptr, point_obs of
// sba_layout.hpp; a record is the observation index of its point term) in the visiting order of the packed
// form with `lanes` lanes, and each point's count. Host-side helper (testbenches, host drivers); returns
// the number of records.
inline long pack_point_block_terms(int first, int n, int lanes, const int point_ptr[], const int point_obs[],
                                   int term_count[], int terms[]) {
  return visit_point_groups(first, n, lanes, point_ptr, point_obs, term_count, [&](long t, int o) { terms[t] = o; });
}

// @param n            points of this call (<= MaxPoints)
// Returns kTooLarge (nothing written) if n exceeds MaxPoints or the counts more than MaxTerms terms,
// kBadLayout (V and eps_b undefined) if a term names a point term outside MaxObs (the access is clamped,
// never outside the arrays), else kOk.
template <class T, int MaxPoints, int MaxTerms, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus point_blocks_packed(int n, const int term_count[MaxPoints], const int terms[MaxTerms],
                              const AxiWord512<T> pt[MaxObs * PointBlocksWords<T>::kTerm],
                              AxiWord512<T> v[MaxPoints * PointBlocksWords<T>::kV],
                              AxiWord512<T> eps_b[MaxPoints * PointBlocksWords<T>::kOut]) {
  typedef PointBlocksWords<T> Wd;
  static_assert(Wd::kOut == 1, "eps_b_i fits one word");
  constexpr int kTermII = Wd::kTermII;  // pragma arguments: plain constexpr names (UG1399)
  constexpr int L = point_block_lanes<T, Fpu>();
  constexpr int kAvgTrips = 8 * MaxPoints;
  (void)kTermII;  // used by pragmas only
  (void)kAvgTrips;
  if (n < 0 || n > MaxPoints) return SbaStatus::kTooLarge;
  // Sizes first, so that nothing is written when one is out of range: one count per clock into the
  // on-chip copy, each group's longest list (K_g, at least 1) and the call's trips on the way.
  int counts[MaxPoints];
  int group_trips[(MaxPoints + L - 1) / L];
  long trips = 0;
  if (!load_point_group_counts<MaxPoints, MaxTerms, L>(term_count, n, counts, group_trips, trips)) {
    return SbaStatus::kTooLarge;
  }
  T acc[L][kPointTermScalars];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  clear_lanes<T, kPointTermScalars, L>(acc);
  bool bad = false;
  int t = 0;
  PointGroupTrip at = {0, 0, 0, n > 0 ? group_trips[0] : 0};
PointBlocksPackedTrips:
  for (long trip = 0; trip < trips; ++trip) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kAvgTrips
#pragma HLS PIPELINE II=kTermII
    const int i = at.g + at.l;
    const bool live = i < n;
    const int len = live ? counts[i] : 0;
    T term[kPointTermScalars];
#pragma HLS ARRAY_PARTITION variable=term complete
  PointBlocksPackedZero:
    for (int e = 0; e < kPointTermScalars; ++e) {
#pragma HLS UNROLL
      term[e] = T(0);
    }
    const bool has_term = at.k < len;
    if (has_term) {
      const int o = terms[t];
      ++t;
      const bool ok = o >= 0 && o < MaxObs;
      bad = bad || !ok;
      unpack_words<T, kPointTermScalars, Wd::kTerm>(pt + static_cast<long>(Wd::kTerm) * (ok ? o : 0), term);
    }
    T sum[kPointTermScalars];
  PointBlocksPackedAdd:
    for (int e = 0; e < kPointTermScalars; ++e) {
#pragma HLS UNROLL
      sum[e] = has_term ? acc[0][e] + term[e] : acc[0][e];
    }
    const bool last = live && at.k == (len > 0 ? len - 1 : 0);
    if (last) {
      T full[kVBlock], eb[kPnp];
#pragma HLS ARRAY_PARTITION variable=full complete
      unpack_upper<T, kPnp>(sum, full);
    PointBlocksPackedEps:
      for (int r = 0; r < kPnp; ++r) eb[r] = sum[kVUpper + r];
      pack_words<T, kVBlock, Wd::kV>(full, v + static_cast<long>(Wd::kV) * i);
      pack_words<T, kPnp, 1>(eb, eps_b + i);
    }
    // The front's new sum to the back (0 after its point's last term), every lane one place forward.
    rotate_point_lanes<T, kPointTermScalars, L>(acc, sum, last);
    next_point_group_trip(at, L, n, group_trips);
  }
  return bad ? SbaStatus::kBadLayout : SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
