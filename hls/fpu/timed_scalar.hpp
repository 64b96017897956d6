// An instrumented scalar for the cycle and resource model: running a kernel's datapath on Timed<Fpu>
// instead of float/double records, for every value, the cycle at which a fully pipelined ASAP schedule
// has it ready (inputs at cycle 0, each operator adding its latency from the Fpu table), and counts the
// operators the datapath instantiates. The pipeline depth of a loop body and its DSP cost then come
// from the code itself rather than from a hand count.
//
// Used only on the host by the model; it is plain C++ without heap or I/O, like the kernels.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"

namespace lmhls {

struct OpCounts {
  long add = 0, mul = 0, div = 0, sqrt = 0, cmp = 0;
};

// The operators counted between two readings of the counters.
inline OpCounts operator-(const OpCounts& after, const OpCounts& before) {
  OpCounts d;
  d.add = after.add - before.add;
  d.mul = after.mul - before.mul;
  d.div = after.div - before.div;
  d.sqrt = after.sqrt - before.sqrt;
  d.cmp = after.cmp - before.cmp;
  return d;
}

template <class Fpu>
struct Timed {
  double v = 0;  // the value, so control decisions (branches on comparisons) follow the real data
  long t = 0;    // cycle at which the value is ready

  Timed() = default;
  Timed(double value) : v(value), t(0) {}  // constants and inputs are ready at cycle 0
  Timed(double value, long ready) : v(value), t(ready) {}

  static OpCounts& counts() {
    static OpCounts c;
    return c;
  }
  static long later(long a, long b) { return a > b ? a : b; }
};

template <class Fpu>
inline Timed<Fpu> operator+(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().add;
  return {a.v + b.v, Timed<Fpu>::later(a.t, b.t) + Fpu::kAddLatency};
}
template <class Fpu>
inline Timed<Fpu> operator-(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().add;
  return {a.v - b.v, Timed<Fpu>::later(a.t, b.t) + Fpu::kAddLatency};
}
template <class Fpu>
inline Timed<Fpu> operator-(const Timed<Fpu>& a) {
  return {-a.v, a.t};  // sign flip: free in hardware
}
template <class Fpu>
inline Timed<Fpu> operator*(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().mul;
  return {a.v * b.v, Timed<Fpu>::later(a.t, b.t) + Fpu::kMulLatency};
}
template <class Fpu>
inline Timed<Fpu> operator/(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().div;
  return {a.v / b.v, Timed<Fpu>::later(a.t, b.t) + Fpu::kDivLatency};
}
template <class Fpu>
inline Timed<Fpu> sqrt(const Timed<Fpu>& a) {
  ++Timed<Fpu>::counts().sqrt;
  return {std::sqrt(a.v), a.t + Fpu::kSqrtLatency};
}
// Natural logarithm (Cauchy loss only). The FPU table has no log entry; we charge a divide plus a
// multiply, the cost of a table-based log core (counted as a divider). An approximation: the stream
// model's Cauchy figures (the image path's default loss) carry it.
template <class Fpu>
inline Timed<Fpu> log(const Timed<Fpu>& a) {
  ++Timed<Fpu>::counts().div;
  return {std::log(a.v), a.t + Fpu::kDivLatency + Fpu::kMulLatency};
}
template <class Fpu>
inline bool operator<(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().cmp;
  return a.v < b.v;
}
template <class Fpu>
inline bool operator<=(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().cmp;
  return a.v <= b.v;
}
template <class Fpu>
inline bool operator>(const Timed<Fpu>& a, const Timed<Fpu>& b) { return b < a; }
template <class Fpu>
inline bool operator>=(const Timed<Fpu>& a, const Timed<Fpu>& b) { return b <= a; }
template <class Fpu>
inline bool operator==(const Timed<Fpu>& a, const Timed<Fpu>& b) {
  ++Timed<Fpu>::counts().cmp;
  return a.v == b.v;
}

template <class Fpu>
inline long dsp_of(const OpCounts& c) {
  return c.add * Fpu::kAddDsp + c.mul * Fpu::kMulDsp + c.div * Fpu::kDivDsp + c.sqrt * Fpu::kSqrtDsp +
         c.cmp * Fpu::kCmpDsp;
}

}  // namespace lmhls
