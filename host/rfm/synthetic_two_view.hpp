// Deterministic synthetic two-view data: a random non-planar point cloud seen by two pinhole cameras,
// with Gaussian pixel noise. Used by the tests, the benchmarks and scripts/make_sample_matches.sh.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "host/rfm/refine.hpp"

namespace lmhls {

struct TwoViewSpec {
  int matches = 96;
  double noise_px = 0.5;
  std::uint64_t seed = 1;
  int width = 640, height = 480;
  double focal_px = 800;
  double baseline = 1.0;        // camera 2 centre offset, scene units (scene depth 4..10)
  double rotation_deg = 10;     // rotation of camera 2 about an oblique axis
  double outlier_fraction = 0;  // matches replaced by uniform random pixels in image 2
};

struct TwoView {
  std::vector<Match> noisy;  // what a matcher would report
  std::vector<Match> exact;  // the true projections
  Eigen::Matrix3d F_true;    // x2^T F x1 = 0, canonical scale
};

TwoView make_two_view(const TwoViewSpec& spec);

// A small portable generator (SplitMix64 + Box–Muller), so data are the same on every platform and
// standard library.
class DeterministicRng {
 public:
  explicit DeterministicRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1)
  double normal();

 private:
  std::uint64_t state_;
};

}  // namespace lmhls
