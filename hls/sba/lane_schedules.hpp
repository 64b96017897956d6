// The two lane-parallel schedules the SBA sums share (normal_blocks.hpp, gradients.hpp,
// back_substitution.hpp), written once. A Term functor maps an observation index o to the N values it adds
// (term(o, v)); the schedules only decide which partial sum receives it and when.
//
// Camera lanes (accumulate_lanes): one long list (a camera's hundreds of contiguous observations) summed
// into L = adder-latency interleaved partial sums, term t into lane t mod L, so one term enters per clock
// although an add takes L clocks; the lanes are folded by an adder tree at the end (seed Fig. 5-6).
//
// Point groups (accumulate_point_group): many short lists (a point has 2..~40 observations), too short to
// amortise a fold each. The L lanes hold L consecutive points g .. g+L-1 instead: term k of point g+l enters
// lane l at clock k L + l, so each lane sees a new term every L clocks (= the adder latency, no stall) and
// ends holding its point's complete sum, without a fold. A group takes L x (its longest list) clocks;
// shorter lists leave their lane idle (the cycle model counts it).
#pragma once

#include "hls/common/accumulator.hpp"

namespace lmhls {
namespace sba {

// Accumulator lanes when a term enters every II clocks: a lane must wait La clocks for its previous sum,
// so ceil(La / II) lanes keep the adder busy (L = La at full rate, 1 lane from II >= La).
template <class Fpu, int II>
constexpr int lanes_at_ii() {
  return (Fpu::kAddLatency + II - 1) / II;
}

// Entry e of the Lanes partial sums acc[.][e], folded by the adder tree (tree_reduce).
template <class T, int N, int Lanes>
inline T fold_lane_entry(const T acc[Lanes][N], int e) {
  T v[Lanes];
LanesFoldLanes:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
    v[l] = acc[l][e];
  }
  return tree_reduce<T, Lanes>(v);
}

// The packed point-group loops' lanes (point_blocks_packed, back_sub_packed) as a shift register: after
// each trip every lane moves one place to the front and `back` goes to the back, or zeros when `clear` (its
// point's last term was added), so every index is a constant.
template <class T, int N, int Lanes>
inline void rotate_point_lanes(T lanes[Lanes][N], const T back[N], bool clear) {
PointLanesShift:
  for (int q = 0; q < Lanes - 1; ++q) {
#pragma HLS UNROLL
  PointLanesShiftEntries:
    for (int e = 0; e < N; ++e) lanes[q][e] = lanes[q + 1][e];
  }
PointLanesBack:
  for (int e = 0; e < N; ++e) {
#pragma HLS UNROLL
    lanes[Lanes - 1][e] = clear ? T(0) : back[e];
  }
}

// Where a packed point-group loop is: lane l of the group of points g .. g + Lanes - 1, its term k;
// group_len = the group's longest count (its trips per lane).
struct PointGroupTrip {
  int g, k, l, group_len;
};

// The trip after p in visit_point_groups' order: the next lane, then the next term, then the next group
// (group_trips[g / lanes] the trips per lane of group g, n points in all).
inline void next_point_group_trip(PointGroupTrip& p, int lanes, int n, const int group_trips[]) {
  if (p.l < lanes - 1) {
    ++p.l;
  } else {
    p.l = 0;
    if (p.k < p.group_len - 1) {
      ++p.k;
    } else {
      p.k = 0;
      p.g += lanes;
      p.group_len = p.g < n ? group_trips[p.g / lanes] : 0;
    }
  }
}

// lane[e] += term(o)[e]: one observation's terms into one lane of the schedules below.
template <class T, int N, class Term>
inline void add_term_to_lane(const Term& term, int o, T lane[N]) {
  T v[N];
  term(o, v);
LaneAddTerm:
  for (int e = 0; e < N; ++e) {
#pragma HLS UNROLL
    lane[e] += v[e];
  }
}

// out[e] = sum over t < count of term(obs(t))[e], obs(t) = obs_list[first + t] or first + t (obs_list null).
// Term t goes to lane t mod Lanes in static lanes by blocks (hls/common/accumulator.hpp): a pipelined trip
// takes Lanes consecutive terms, the lane loop unrolled, so every lane index is a constant, and a lane's
// next term comes one trip, Lanes clocks, later.
template <class T, int N, int Lanes, class Term>
inline void accumulate_lanes(const int* obs_list, int first, int count, const Term& term, T out[N]) {
  T acc[Lanes][N];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
  clear_lanes<T, N, Lanes>(acc);
  const int blocks = (count + Lanes - 1) / Lanes;
LanesBlocks:
  for (int b = 0; b < blocks; ++b) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=1024
#pragma HLS PIPELINE II=Lanes
  LanesTerms:
    for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
      const int t = b * Lanes + l;
      if (t < count) add_term_to_lane<T, N>(term, obs_list ? obs_list[first + t] : first + t, acc[l]);
    }
  }
LanesFold:
  for (int e = 0; e < N; ++e) out[e] = fold_lane_entry<T, N, Lanes>(acc, e);
}

// The visiting order of the packed point-group loops (the point blocks, the back substitution) over points
// first .. first + n - 1 with `lanes` lanes: per group g of lanes points, trip k lanes + l serves point
// g + l, which has a term there when k is below its count. Writes each point's count to term_count[g + l]
// and calls emit(t, o) for the t-th term in that order, o its observation (point_obs[point_ptr[i] + k]);
// returns the number of terms. Host-side helper of the packers that lay term records out in that order.
template <class Emit>
inline long visit_point_groups(int first, int n, int lanes, const int point_ptr[], const int point_obs[],
                               int term_count[], Emit emit) {
  long t = 0;
VisitPointGroups:
  for (int g = 0; g < n; g += lanes) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
    int kmax = 0;
  VisitPointGroupCounts:
    for (int l = 0; l < lanes && g + l < n; ++l) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=8
      const int i = first + g + l;
      term_count[g + l] = point_ptr[i + 1] - point_ptr[i];
      kmax = term_count[g + l] > kmax ? term_count[g + l] : kmax;
    }
  VisitPointGroupTrips:
    for (int k = 0; k < kmax; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
    VisitPointGroupLanes:
      for (int l = 0; l < lanes && g + l < n; ++l) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=8
        if (k < term_count[g + l]) emit(t++, point_obs[point_ptr[first + g + l] + k]);
      }
    }
  }
  return t;
}

// acc[l][e] = sum over point g + l's observations o of term(o)[e], for l < Lanes (0 past n); o is
// point_obs[k] for position k of the point's list, or k itself when point_obs is null (blocks stored in
// point order).
template <class T, int N, int Lanes, class Term>
inline void accumulate_point_group(int g, int n, const int* point_ptr, const int* point_obs, const Term& term,
                                   T acc[Lanes][N]) {
  int len[Lanes];
  int kmax = 0;
PointGroupSetup:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
    len[l] = (g + l < n) ? point_ptr[g + l + 1] - point_ptr[g + l] : 0;
    kmax = len[l] > kmax ? len[l] : kmax;
  PointGroupClear:
    for (int e = 0; e < N; ++e) acc[l][e] = T(0);
  }
PointGroupTerms:
  for (int k = 0; k < kmax; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=64
#pragma HLS PIPELINE II=Lanes
  PointGroupLanes:
    for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
      // Static lanes by blocks: trip k takes term k of each of the group's points, lane l a constant.
      if (k < len[l]) {
        const int pos = point_ptr[g + l] + k;
        add_term_to_lane<T, N>(term, point_obs ? point_obs[pos] : pos, acc[l]);
      }
    }
  }
}

}  // namespace sba
}  // namespace lmhls
