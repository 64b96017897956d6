// L-lane accumulator and inner product (hls/common/accumulator.hpp) against a naive sum, at sizes 1,
// L-1, L, L+1 and the maximum. Integers-valued terms make every partial sum exact in float and double,
// so the lane/tree order cannot hide behind rounding: results must be equal.
#include <gtest/gtest.h>

#include <cmath>

#include "hls/common/accumulator.hpp"

namespace {

constexpr int kMax = 257;

template <class T, int Lanes>
void check_sizes() {
  T a[kMax], b[kMax];
  for (int i = 0; i < kMax; ++i) {
    a[i] = T((i * 7) % 13 - 6);
    b[i] = T((i * 5) % 11 - 5);
  }
  for (int n : {1, Lanes - 1, Lanes, Lanes + 1, kMax - 1, kMax}) {
    if (n < 1) continue;
    T naive = 0;
    lmhls::LaneAccumulator<T, Lanes> acc;
    acc.clear();
    for (int i = 0; i < n; ++i) {
      naive += a[i] * b[i];
      acc.add(a[i] * b[i]);
    }
    EXPECT_EQ((lmhls::inner_product<T, kMax, Lanes>(a, b, n)), naive) << "n=" << n << " lanes=" << Lanes;
    EXPECT_EQ(acc.sum(), naive) << "n=" << n << " lanes=" << Lanes;
  }
}

TEST(Accumulator, MatchesNaiveSumFloat) {
  check_sizes<float, 1>();
  check_sizes<float, 3>();
  check_sizes<float, 4>();
  check_sizes<float, 5>();
}
TEST(Accumulator, MatchesNaiveSumDouble) {
  check_sizes<double, 4>();
  check_sizes<double, 5>();
  check_sizes<double, 7>();
}

// The rotating accumulator adds each term to the partial sum of its class i mod Lanes and folds the classes
// in order, and strided_dot's trips of Lanes products add product k to lane k mod Lanes (a partly filled
// last trip leaves the other lanes alone): both equal, bit for bit, the round-robin over fixed lanes, on
// terms whose magnitudes differ so much that any other grouping or order rounds differently.
template <class T, int Lanes>
void check_round_robin_bits() {
  constexpr int kMaxN = 4 * Lanes + 1, kStride = 3;
  for (int n = 0; n <= kMaxN; ++n) {
    T fixed[Lanes] = {};
    T a[kStride * kMaxN] = {}, b[kMaxN] = {};
    lmhls::LaneAccumulator<T, Lanes> acc;
    acc.clear();
    for (int i = 0; i < n; ++i) {
      const T term = T(std::ldexp(1.0 + 0.37 * i, (i * 11) % 40 - 20)) * T(i % 3 == 0 ? -1 : 1);
      fixed[i % Lanes] = fixed[i % Lanes] + term;
      acc.add(term);
      a[kStride * i] = term;  // products term x 1, exact
      b[i] = T(1);
    }
    const T round_robin = lmhls::tree_reduce<T, Lanes>(fixed);
    EXPECT_EQ(acc.sum(), round_robin) << "n=" << n << " lanes=" << Lanes;
    EXPECT_EQ((lmhls::strided_dot<T, kMaxN, Lanes>(a, kStride, b, 1, n)), round_robin)
        << "strided_dot, n=" << n << " lanes=" << Lanes;
  }
}

TEST(Accumulator, RotatingLanesAreTheRoundRobinBitForBit) {
  check_round_robin_bits<float, 1>();
  check_round_robin_bits<float, 4>();
  check_round_robin_bits<float, 5>();
  check_round_robin_bits<double, 5>();
  check_round_robin_bits<double, 8>();
}

TEST(Accumulator, TreeReduceNonPowerOfTwo) {
  double v[5] = {1, 2, 3, 4, 5};
  EXPECT_EQ((lmhls::tree_reduce<double, 5>(v)), 15);
}

}  // namespace
