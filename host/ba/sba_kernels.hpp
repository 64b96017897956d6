// Host instantiation of the hls/sba kernels: the maxima the C-simulation build is sized for (the arrays
// are the host's contiguous buffers, so the maxima only bound the runtime sizes) and the checks that a
// problem fits them.
#pragma once

#include "hls/fpu/fpu_traits.hpp"

namespace lmhls::ba {

struct HostMaxima {
  static constexpr int kCameras = 1 << 16;
  static constexpr int kPoints = 1 << 24;
  static constexpr int kObs = 1 << 26;     // W, Y: 27 words per observation stays below 2^31
  static constexpr int kPairs = 1 << 24;   // S tiles: 81 words per pair stays below 2^31
  static constexpr int kTerms = 1 << 30;
};

}  // namespace lmhls::ba
