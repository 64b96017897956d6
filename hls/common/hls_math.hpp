// Scalar helpers shared by every kernel.
//
// Kernels call these instead of <cmath> directly so that the same template can be instantiated with
// float, double, or the instrumented scalar types of hls/fpu/ (which count operators and track the
// ready time of each value to derive pipeline depths from the code itself).
#pragma once

#include <cmath>
#include <limits>

namespace lmhls {

template <class T>
inline T hls_sqrt(const T& x) {
  using std::sqrt;
  return sqrt(x);
}

// sin, cos and atan found by argument-dependent lookup, so the instrumented scalar types bring their own.
template <class T>
inline T hls_sin(const T& x) {
  using std::sin;
  return sin(x);
}

template <class T>
inline T hls_cos(const T& x) {
  using std::cos;
  return cos(x);
}

template <class T>
inline T hls_atan(const T& x) {
  using std::atan;
  return atan(x);
}

template <class T>
inline T hls_abs(const T& x) {
  return x < T(0) ? T(-x) : x;
}

template <class T>
inline T hls_max(const T& a, const T& b) {
  return a < b ? b : a;
}

template <class T>
inline T hls_min(const T& a, const T& b) {
  return b < a ? b : a;
}

// Finite test: x - x is 0 for every finite x and NaN for NaN and +-inf (IEEE 754), so one subtractor and
// one comparator decide it, and it works unchanged for the instrumented scalar types. (Not valid under
// -ffast-math, which this project never uses.)
template <class T>
inline bool hls_isfinite(const T& x) {
  return (x - x) == T(0);
}

// Machine epsilon of the working precision, for tolerances written once for float and double.
template <class T>
struct NumericTraits {
  static constexpr double kEps = std::numeric_limits<T>::epsilon();
};

}  // namespace lmhls
