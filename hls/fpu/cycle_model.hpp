// Cycle model built from the kernels' own schedule.
//
// A pipelined loop with iteration latency `depth`, initiation interval `ii` and `trip` iterations takes
//   cycles = depth + ii * (trip - 1)        (0 for trip <= 0).
// An accumulation of n products into `lanes` interleaved partial sums with adder latency La: a lane can
// take a new input every La cycles, so with lanes >= La the loop runs at II = 1 and with fewer lanes at
// II = ceil(La / lanes). The loop drains after its last add (La) and then folds the lanes in a tree of
// ceil(log2(lanes)) adder levels:
//   cycles = ii_eff * (n - 1) + mul + La + ceil(log2(lanes)) * La.
// Stage cycle functions of each kernel are written in terms of these primitives and the Fpu table, next
// to the code they describe.
#pragma once

#include "hls/fpu/fpu_traits.hpp"

namespace lmhls {

constexpr long pipelined_loop_cycles(long depth, long ii, long trip) {
  return trip <= 0 ? 0 : depth + ii * (trip - 1);
}

constexpr long ceil_div(long a, long b) { return (a + b - 1) / b; }

// Effective initiation interval of an accumulation loop with `lanes` partial sums.
template <class Fpu>
constexpr long accumulator_ii(int lanes) {
  return lanes >= Fpu::kAddLatency ? 1 : ceil_div(Fpu::kAddLatency, lanes);
}

// Cycles of one inner product of length n as strided_dot runs it (hls/common/accumulator.hpp): ceil(n / L)
// trips of L products, a trip every L clocks (every L x accumulator_ii clocks when L is below the adder
// latency), the last product of a trip entering L - 1 clocks after its first; then the tree.
template <class Fpu>
constexpr long inner_product_cycles(long n, int lanes) {
  return n <= 0 ? 0
                : pipelined_loop_cycles(Fpu::kMulLatency + Fpu::kAddLatency + (lanes - 1),
                                        lanes * accumulator_ii<Fpu>(lanes), ceil_div(n, lanes)) +
                      FpuStructure<Fpu>::reduction_depth(lanes);
}

// Per-stage cycle counters for one kernel run.
template <int Stages>
struct StageCycles {
  long cycles[Stages];
  void clear() {
  StageCyclesClear:
    for (int s = 0; s < Stages; ++s) cycles[s] = 0;
  }
  long total() const {
    long t = 0;
  StageCyclesTotal:
    for (int s = 0; s < Stages; ++s) t += cycles[s];
    return t;
  }
};

}  // namespace lmhls
