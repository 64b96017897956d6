// Synthetic BAL problems with known truth, for tests and benchmarks.
//
// m cameras on an arc (a full ring from 26 cameras on) at radius 10 around the origin, looking at it, with
// f ~ 500 px and small radial distortion; n points uniform in a ball of radius 2 at the origin. Point i is
// seen by a window of consecutive cameras starting at a home camera (camera i for i < m, so every camera
// observes something; random after that), of random length in [min_views, max_views] (clipped to m), so
// S is banded like a real sequence's. Observations are the true projections plus N(0, noise^2) pixels per
// coordinate; the initial parameters are the truth perturbed by the given standard deviations. Uses its
// own normal sampler over std::mt19937_64, so a seed gives the same problem on every platform.
//
// visibility = kCollection instead models a community photo collection (Dubrovnik, Venice in BAL):
// landmarks on a grid 30 units apart, each with a ball of points (radius 2); every camera photographs one
// landmark from a ring of radius ~10 around it. Landmark popularity is Zipf-like (camera counts ~ 1/rank),
// so a few landmarks have most cameras; camera popularity within a landmark is Pareto-distributed
// (alpha 1.2), and track lengths are heavy-tailed (2 / u^(1/1.5): half the points are seen 2..3 times, a few
// hundreds of times, capped at the landmark's camera count). Points are spread over landmarks in proportion
// to their cameras. One linking camera per pair of grid-neighbouring landmarks in a snake order stands 40
// units back from their midpoint and sees both, so the problem is connected: S has dense diagonal blocks
// (one per landmark) joined by sparse links.
#pragma once

#include <cstdint>

#include "host/ba/bal_problem.hpp"

namespace lmhls::ba {

enum class VisibilityKind { kBanded, kCollection };

struct SyntheticOptions {
  VisibilityKind visibility = VisibilityKind::kBanded;
  int cameras = 16, points = 1000;
  double noise_px = 0.5;
  std::uint64_t seed = 1;
  int min_views = 2, max_views = 6;
  double perturb_rotation = 2e-3;     // rad, per angle-axis component
  double perturb_translation = 2e-2;  // scene units, per component
  double perturb_focal = 2e-3;        // relative
  double perturb_point = 2e-2;        // scene units, per coordinate
};

struct SyntheticProblem {
  BalProblem initial;  // noisy observations, perturbed parameters
  BalProblem truth;    // the same observations, true parameters
};

// Throws UserError(kUsage) for sizes outside 2..100000 cameras, points < cameras, more than 2^26
// observations (collection), or bad view counts (banded).
SyntheticProblem make_synthetic(const SyntheticOptions& options);

}  // namespace lmhls::ba
