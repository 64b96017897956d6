// Hardware choices of the RFM kernel in one traits struct (Vitis Libraries' choleskyTraits style): the FPU
// table, and the structure it implies or that a user may trade for area.
//
// @tparam T         scalar type
// @tparam FpuTable  latency/DSP table (hls/fpu/fpu_traits.hpp); a user's part and clock go here
// @tparam MatchII   clocks per match of the loops over matches (1: one match per clock)
#pragma once

#include "hls/fpu/fpu_traits.hpp"

namespace lmhls {

template <class T, class FpuTable = Kintex7Fpu200<T>, int MatchII = 1>
struct RfmTraits {
  using Fpu = FpuTable;
  // Partial sums per accumulator: the adder latency, so one term enters per clock (seed Fig. 5-6).
  static constexpr int kLanes = FpuStructure<Fpu>::kAccumulatorLanes;
  // Initiation interval of the loops over matches (fused pass, residual operator, forward difference).
  // 1 = one match per clock; a larger II lets the tool share operators (fewer DSPs, more cycles). The
  // results do not depend on it: the lanes below do not change with II.
  static_assert(MatchII >= 1, "at least one clock per match");
  static constexpr int kMatchII = MatchII;
  // Lanes of the stream architecture's fused pass: at least the adder latency (one term per clock per
  // sum), rounded up to a multiple of kSimdScalars so that the C-simulation build processes a block of
  // lanes as whole SIMD vectors (rfm_objective_stream.hpp). 32 bytes = one AVX2 register, two SSE2
  // registers. In hardware extra lanes only add registers: II stays 1, and the final tree of
  // ceil(log2 lanes) adder levels is one level deeper only where the latency is a power of two
  // (Kintex-7 float: 4 -> 8 lanes, +1 level; double: 5 -> 8, same 3 levels).
  static constexpr int kSimdScalars = 32 / int(sizeof(T));
  static constexpr int kPassLanes =
      (FpuStructure<Fpu>::kAccumulatorLanes + kSimdScalars - 1) / kSimdScalars * kSimdScalars;
};

}  // namespace lmhls
