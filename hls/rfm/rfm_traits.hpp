// Hardware choices of the RFM kernel in one traits struct (Vitis Libraries' choleskyTraits style): the FPU
// table, and the structure it implies or that a user may trade for area.
//
// @tparam T         scalar type
// @tparam FpuTable  latency/DSP table (hls/fpu/fpu_traits.hpp); a user's part and clock go here
#pragma once

#include "hls/fpu/fpu_traits.hpp"

namespace lmhls {

template <class T, class FpuTable = Kintex7Fpu200<T>>
struct RfmTraits {
  using Fpu = FpuTable;
  // Partial sums per accumulator: the adder latency, so one term enters per clock (seed Fig. 5-6).
  static constexpr int kLanes = FpuStructure<Fpu>::kAccumulatorLanes;
  // Initiation interval of the loops over matches (fused pass, residual operator, forward difference).
  // 1 = one match per clock; a larger II lets the tool share operators (fewer DSPs, more cycles).
  static constexpr int kMatchII = 1;
};

}  // namespace lmhls
