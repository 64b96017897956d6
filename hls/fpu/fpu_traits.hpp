// Fixed-latency floating-point unit (FPU) tables: latency in clock cycles and DSP48 cost per operator.
//
// One table per part, clock and precision. The same constants size the hardware (accumulator lanes,
// reduction-tree depth, pipeline depths) and feed the cycle model (hls/fpu/cycle_model.hpp), so changing
// the table changes both the structure and the estimate. A user describes their own part by writing a
// struct with the same members and passing it wherever a kernel takes `class Fpu`.
//
// Defaults (Kintex-7 -2, 200 MHz, the seed's KC705 setup):
// - Adder latency 4 at 200 MHz is the seed's own figure (Lee & Jeong 2014, section III.1: "200MHz 동작시,
//   덧셈기의 latency는 4").
// - The other latencies are the operator latencies Vitis HLS schedules at a 5 ns clock on 7-series parts
//   (fmul 3, fdiv/fsqrt 16, dadd 5, dmul 6, ddiv/dsqrt 31 cycles), which match the "low latency" end of
//   the Floating-Point Operator v7.1 core (Xilinx PG060, Resource Utilization tables for Kintex-7).
// - DSP48E1 per operator from PG060's full-DSP configurations on 7-series: single add 2, single multiply 3,
//   double add 3, double multiply 11; divide, square root and compare are built from fabric (0 DSP).
#pragma once

namespace lmhls {

template <class T>
struct Kintex7Fpu200;

template <>
struct Kintex7Fpu200<float> {
  static constexpr double kClockMHz = 200.0;
  static constexpr int kAddLatency = 4;
  static constexpr int kMulLatency = 3;
  static constexpr int kDivLatency = 16;
  static constexpr int kSqrtLatency = 16;
  static constexpr int kCmpLatency = 1;
  static constexpr int kAddDsp = 2;
  static constexpr int kMulDsp = 3;
  static constexpr int kDivDsp = 0;
  static constexpr int kSqrtDsp = 0;
  static constexpr int kCmpDsp = 0;
};

template <>
struct Kintex7Fpu200<double> {
  static constexpr double kClockMHz = 200.0;
  static constexpr int kAddLatency = 5;
  static constexpr int kMulLatency = 6;
  static constexpr int kDivLatency = 31;
  static constexpr int kSqrtLatency = 31;
  static constexpr int kCmpLatency = 1;
  static constexpr int kAddDsp = 3;
  static constexpr int kMulDsp = 11;
  static constexpr int kDivDsp = 0;
  static constexpr int kSqrtDsp = 0;
  static constexpr int kCmpDsp = 0;
};

// ceil(log2(n)) for n >= 1, as a constant expression (no recursion: HLS tools reject it).
constexpr int ceil_log2(int n) {
  int levels = 0;
  int width = 1;
  while (width < n) {
    width *= 2;
    ++levels;
  }
  return levels;
}

// Hardware structure derived from the table.
template <class Fpu>
struct FpuStructure {
  // Interleaved partial sums an accumulator needs so that one input per clock never waits for the adder:
  // lane k receives inputs k, k+L, k+2L, ... and its previous sum is ready exactly L cycles later.
  static constexpr int kAccumulatorLanes = Fpu::kAddLatency;
  // Depth, in cycles, of the adder tree that folds `lanes` partial sums into one.
  static constexpr int reduction_depth(int lanes) { return ceil_log2(lanes) * Fpu::kAddLatency; }
};

}  // namespace lmhls
