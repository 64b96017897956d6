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

// A running sum kept in Lanes partial sums, one per class i mod Lanes of the terms, that rotate through
// a shift register: add() adds its term to the partial sum at the end (lane[Lanes - 1], last updated Lanes
// terms ago), puts the result at the front and moves every other partial one place on. Every index is a
// constant, so the adder reads and writes fixed registers, with no run-time lane multiplexer in front of
// it (the static-lane form of the floating-point accumulation idiom), and the recurrence through the adder
// spans Lanes iterations, >= its latency: a caller's loop pipelines at II = 1 with no DEPENDENCE pragma.
// After term i, position p holds the partial of class (i - p) mod Lanes (by induction: the front gets the
// old end's class, i - Lanes = i mod Lanes, plus term i; position k gets old k - 1's, (i - 1) - (k - 1)).
// sum() puts the classes back in order, the one run-time index, read once after the loop, and folds them
// with tree_reduce: the result is that of a round-robin over fixed lanes, bit for bit.
template <class T, int Lanes>
struct LaneAccumulator {
  static_assert(Lanes >= 1, "an accumulator needs at least one lane");
  T lane[Lanes];
  int next;  // the class of the next term (terms added, mod Lanes)

  void clear() {
  ClearLanes:
    for (int k = 0; k < Lanes; ++k) {
#pragma HLS UNROLL
      lane[k] = T(0);
    }
    next = 0;
  }

  void add(const T& term) {
    const T s = lane[Lanes - 1] + term;
  RotateLanes:
    for (int k = Lanes - 1; k > 0; --k) {
#pragma HLS UNROLL
      lane[k] = lane[k - 1];
    }
    lane[0] = s;
    next = (next == Lanes - 1) ? 0 : next + 1;
  }

  T sum() const {
    T by_class[Lanes];
  OrderLanes:
    for (int c = 0; c < Lanes; ++c) {
#pragma HLS UNROLL
      const int p = next - 1 - c;  // in [-Lanes, Lanes - 2]
      by_class[c] = lane[p < 0 ? p + Lanes : p];
    }
    return tree_reduce<T, Lanes>(by_class);
  }
};

// Many running sums fed in the same clock (every entry of J_i^T J_i in the RFM fused pass) are kept as a
// plain array acc[sum][lane] indexed by the pipelined loop's own lane index: see
// RfmStreamObjective::residuals_and_normal_equations (hls/rfm/rfm_objective_stream.hpp), which carries
// the DEPENDENCE pragma and its proof where the lane is chosen at run time.

// sum_{k < count} a[k * sa] * b[k * sb], one product per clock into Lanes partial sums folded by the adder
// tree; count <= MaxN (sa = dim walks a column of a row-major matrix).
template <class T, int MaxN, int Lanes>
inline T strided_dot(const T* a, int sa, const T* b, int sb, int count) {
  T partial[Lanes];
#pragma HLS ARRAY_PARTITION variable=partial complete
DotClear:
  for (int l = 0; l < Lanes; ++l) {
#pragma HLS UNROLL
    partial[l] = T(0);
  }
  int lane = 0;
DotTerms:
  for (int k = 0; k < count; ++k) {
#pragma HLS LOOP_TRIPCOUNT min=0 max=MaxN
#pragma HLS PIPELINE II=1
#pragma HLS DEPENDENCE variable=partial inter distance=Lanes true
    partial[lane] += a[k * sa] * b[k * sb];
    lane = (lane == Lanes - 1) ? 0 : lane + 1;
  }
  return tree_reduce<T, Lanes>(partial);
}

// sum_{i < n} a[i] * b[i], one product per clock into Lanes partial sums. n <= MaxN.
template <class T, int MaxN, int Lanes>
inline T inner_product(const T a[MaxN], const T b[MaxN], int n) {
  return strided_dot<T, MaxN, Lanes>(a, 1, b, 1, n);
}

}  // namespace lmhls
