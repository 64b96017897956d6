// The problem the device tests cut into camera runs: 4500 cameras seeing 2 or 3 of 9000 points each, more
// cameras than one camera run holds (4096), so every camera-side top takes two calls.
#pragma once

#include "host/ba/synthetic.hpp"

namespace lmhls::device {

inline ba::BalProblem camera_runs_scene() {
  ba::SyntheticOptions so;
  so.cameras = 4500;
  so.points = 9000;
  so.seed = 8;
  so.min_views = 2;
  so.max_views = 3;
  return ba::make_synthetic(so).initial;
}

}  // namespace lmhls::device
