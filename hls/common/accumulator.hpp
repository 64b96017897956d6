// Latency-hiding accumulation: L interleaved partial sums and a final adder tree (seed Fig. 5-6).
//
// A floating-point adder of latency L cannot add a new term to a single running sum every clock: the
// previous sum is ready only L cycles later. Giving each of L lanes every L-th term (term i goes to lane
// i mod L) lets one term enter per clock; after the last term the L lanes are folded by a tree of
// ceil(log2 L) adder levels. Floating-point addition is not associative, so the result differs from a
// left-to-right sum by rounding only (bounded by (n/L + log2 L) * eps * sum|terms|).
//
// @tparam Lanes  number of partial sums; the kernels pass FpuStructure<Fpu>::kAccumulatorLanes (= adder
//                latency) so the structure follows the FPU table.
#pragma once

namespace lmhls {

// Folds v[0..N) into v[0] pairwise: level k adds v[i + 2^k] into v[i]. Destroys v.
template <class T, int N>
inline T tree_reduce(T v[N]) {
TreeLevels:
  for (int stride = 1; stride < N; stride *= 2) {
#pragma HLS UNROLL
  TreePairs:
    for (int i = 0; i + stride < N; i += 2 * stride) {
#pragma HLS UNROLL
      v[i] = v[i] + v[i + stride];
    }
  }
  return v[0];
}

// tree_reduce<T, 9> written out: (((v0 + v1) + (v2 + v3)) + ((v4 + v5) + (v6 + v7))) + v8, the same additions
// in the same order, so the same bits. The 9-term sums of the SBA kernels (a row of a 9x9 block, W^T p) use
// it: a CPU compiler keeps the written-out tree in registers, where it may leave tree_reduce's loops as
// loops (the HLS UNROLL pragmas are for the HLS tool only). Does not modify v.
template <class T>
inline T tree_sum9(const T v[9]) {
  return (((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]))) + v[8];
}

// The N-term tree sum without modifying v: tree_sum9 for 9 terms (every BAL camera row), tree_reduce on a
// copy for other widths (the wider camera models of opencv_camera.hpp). The same additions in the same
// order either way.
template <class T, int N>
struct TreeSum {
  static T of(const T v[N]) {
    T c[N];
  TreeSumCopy:
    for (int i = 0; i < N; ++i) {
#pragma HLS UNROLL
      c[i] = v[i];
    }
    return tree_reduce<T, N>(c);
  }
};
template <class T>
struct TreeSum<T, 9> {
  static T of(const T v[9]) { return tree_sum9(v); }
};
template <class T, int N>
inline T tree_sum(const T v[N]) {
  return TreeSum<T, N>::of(v);
}

// All Lanes partial sums of N entries to zero (registers: every index a constant).
template <class T, int N, int Lanes>
inline void clear_lanes(T acc[Lanes][N]) {
LanesClear:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
  LanesClearEntries:
    for (int e = 0; e < N; ++e) {
#pragma HLS UNROLL
      acc[l][e] = T(0);
    }
  }
}

// Static-lane accumulation: N running sums, each kept in Lanes partial sums (term t of a sum goes to the
// partial of class t mod Lanes), the partials held as a shift register rather than an indexed array.
// Each term adds to the front place; the new partial goes to the back while every other place moves one
// forward. Every index is a constant, so the adders read and write fixed registers with no run-time lane
// multiplexer on their feedback path (the static-lane form of the floating-point accumulation idiom, AMD
// AR 62859), and a partial returns to the front Lanes terms after it left it: at II clocks a term, the
// recurrence through an adder spans Lanes x II clocks, which covers its latency when Lanes >= the adder
// latency, so a caller's loop pipelines with no DEPENDENCE pragma. It must not carry one on the lanes
// either: each move is a dependence of distance 1, which "inter distance=Lanes" would tell the tool to
// ignore (a move scheduled before the previous trip's sum is written reads a stale partial).
//
// Where class c is: after n terms it sits at place (c - n) mod Lanes (by induction: the front's partial,
// of class n mod Lanes, takes term n and goes to the back, place Lanes - 1 = (n - (n + 1)) mod Lanes; every
// other place p moves to p - 1). fold_rotating_lane_entry puts the classes back in order (the one
// run-time index, read once after the loop) and folds them with tree_reduce, so the sum is that of a
// round-robin over fixed lanes, bit for bit.
//
// The other static-lane form, by blocks: where a loop reads its terms from arrays, a pipelined trip takes
// Lanes consecutive terms with the lane loop unrolled, so each copy's lane index is a constant
// (sum_in_lane_blocks below, strided_dot and the RFM Cauchy pass; the RFM fused pass, whose trip feeds
// every sum of J^T W J at once, hls/rfm/rfm_objective_stream.hpp). In C-simulation its lanes are
// contiguous and vectorise, where the shift register's moves would not. Every
// lane-parallel sum of hls/ takes one of the two forms: the shipped tops', the PCG datapath's (the tile
// product, schur_diagonal_blocks; no top yet) and the flat kernels' the host runs (lane_schedules.hpp's
// camera lanes and point groups, the flat S-tile engine); none selects its lane at run time.
template <class T, int N, int Lanes>
inline void add_to_rotating_lanes(T acc[Lanes][N], const T v[N]) {
  static_assert(Lanes >= 1, "an accumulator needs at least one lane");
  T sum[N];
RotatingLanesAdd:
  for (int e = 0; e < N; ++e) {
#pragma HLS UNROLL
    sum[e] = acc[0][e] + v[e];
  }
RotatingLanesShift:
  for (int q = 0; q < Lanes - 1; ++q) {
#pragma HLS UNROLL
  RotatingLanesShiftEntries:
    for (int e = 0; e < N; ++e) {
#pragma HLS UNROLL
      acc[q][e] = acc[q + 1][e];
    }
  }
RotatingLanesBack:
  for (int e = 0; e < N; ++e) {
#pragma HLS UNROLL
    acc[Lanes - 1][e] = sum[e];
  }
}

// Sum e of rotating lanes that took n terms (next = n mod Lanes): its classes in order, folded by
// tree_reduce (the lane of term 0 first).
template <class T, int N, int Lanes>
inline T fold_rotating_lane_entry(const T acc[Lanes][N], int next, int e) {
  T v[Lanes];
RotatingLanesOrder:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
    v[l] = acc[(l + Lanes - next) % Lanes][e];
  }
  return tree_reduce<T, Lanes>(v);
}

// One running sum in rotating lanes (N = 1), with its count of terms mod Lanes.
template <class T, int Lanes>
struct LaneAccumulator {
  T lane[Lanes][1];
  int next;  // the class of the next term (terms added, mod Lanes)

  void clear() {
  ClearLanes:
    for (int k = 0; k < Lanes; ++k) {
#pragma HLS UNROLL
      lane[k][0] = T(0);
    }
    next = 0;
  }

  void add(const T& term) {
    add_to_rotating_lanes<T, 1, Lanes>(lane, &term);
    next = (next == Lanes - 1) ? 0 : next + 1;
  }

  T sum() const { return fold_rotating_lane_entry<T, 1, Lanes>(lane, next, 0); }
};

// sum_{k < count} term(k), count <= MaxN, a term every TermII clocks into Lanes partial sums folded by the
// adder tree, in static lanes by blocks: a pipelined trip takes Lanes consecutive terms, the lane loop
// unrolled so each copy adds into a lane whose index is a constant, and a lane's next update is one trip,
// Lanes x TermII clocks, later (Lanes >= the adder latency). A trip's terms share one datapath Lanes x
// TermII ways (II = Lanes x TermII), so the loop has the operators and the clocks of one term every
// TermII clocks: depth + TermII (Lanes ceil(count / Lanes) - 1).
// Term k goes to lane k mod Lanes (a partly filled last trip leaves the other lanes alone) and the lanes
// are folded in order: the round-robin's sum, bit for bit. Term is a functor T operator()(int k) const.
template <class T, int MaxN, int Lanes, int TermII = 1, class Term>
inline T sum_in_lane_blocks(int count, const Term& term) {
  constexpr int kTripII = Lanes * TermII;
  (void)kTripII;  // used by the pragma only
  constexpr int kMaxBlocks = (MaxN + Lanes - 1) / Lanes;
  (void)kMaxBlocks;  // used by the pragma only
  T partial[Lanes];
#pragma HLS ARRAY_PARTITION variable=partial complete
LaneBlocksClear:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
    partial[l] = T(0);
  }
  const int blocks = (count + Lanes - 1) / Lanes;
LaneBlocks:
  for (int q = 0; q < blocks; ++q) {
#pragma HLS LOOP_TRIPCOUNT min=0 max=kMaxBlocks
#pragma HLS PIPELINE II=kTripII
  LaneBlocksLanes:
    for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
      const int k = q * Lanes + l;
      if (k < count) partial[l] += term(k);
    }
  }
  return tree_reduce<T, Lanes>(partial);
}

template <class T>
struct StridedProduct {
  const T* a;
  int sa;
  const T* b;
  int sb;
  T operator()(int k) const { return a[k * sa] * b[k * sb]; }
};

// sum_{k < count} a[k * sa] * b[k * sb] (sa = dim walks a column of a row-major matrix), count <= MaxN.
template <class T, int MaxN, int Lanes>
inline T strided_dot(const T* a, int sa, const T* b, int sb, int count) {
  return sum_in_lane_blocks<T, MaxN, Lanes>(count, StridedProduct<T>{a, sa, b, sb});
}

// sum_{i < n} a[i] * b[i], one product per clock into Lanes partial sums. n <= MaxN.
template <class T, int MaxN, int Lanes>
inline T inner_product(const T a[MaxN], const T b[MaxN], int n) {
  return strided_dot<T, MaxN, Lanes>(a, 1, b, 1, n);
}

}  // namespace lmhls
