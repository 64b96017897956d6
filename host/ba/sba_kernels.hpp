// Host instantiation of the hls/sba kernels: the maxima the C-simulation build is sized for (the arrays
// are the host's contiguous buffers, so the maxima only bound the runtime sizes) and the checks that a
// problem fits them.
#pragma once

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls::ba {

// Every array bound the kernels declare (a maximum times the words per element, an int) must stay below
// 2^31: the widest per-element blocks are W and Y (3 Cnp words per observation) and the S tiles (Cnp^2 per
// pair). For BAL's 9 parameters that allows 2^26 observations and 2^24 pairs; for the OpenCV cameras' 14
// (42 and 196 words) half of each, 2^25 observations and 2^23 pairs.
template <int Cnp = sba::kCnp>
struct HostMaximaFor {
  static constexpr int kCameras = 1 << 16;
  static constexpr int kPoints = 1 << 24;
  static constexpr int kObs = Cnp <= 9 ? 1 << 26 : 1 << 25;
  static constexpr int kPairs = Cnp <= 9 ? 1 << 24 : 1 << 23;
  static constexpr int kTerms = 1 << 30;
  static_assert(3L * Cnp * kObs < (1L << 31) && 1L * Cnp * Cnp * kPairs < (1L << 31) &&
                    1L * Cnp * Cnp * kCameras < (1L << 31),
                "array bounds in int");
};
typedef HostMaximaFor<> HostMaxima;

}  // namespace lmhls::ba
