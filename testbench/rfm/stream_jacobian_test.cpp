// The stream architecture's analytic Jacobian row against central differences of its own residual through
// the Cayley retraction, in double. Central differences with step 1e-6 have truncation error ~1e-12 and
// rounding error ~1e-10 relative, so 1e-6 relative agreement is a sharp check of the derivation.
#include <gtest/gtest.h>

#include <random>

#include "hls/fpu/fpu_traits.hpp"
#include "hls/rfm/rfm_objective_stream.hpp"

namespace {

using Objective = lmhls::RfmStreamObjective<double, 8, lmhls::RfmTraits<double>>;

double residual_at(const Objective& obj, const Objective::State& x, const double m[4]) {
  double row[7];
  return lmhls::stream_match_row(x.U, x.V, x.s, obj.kind, obj.w1, obj.w2, obj.iw1, obj.iw2, m[0], m[1], m[2], m[3], row);
}

void check_kind(lmhls::RfmResidual kind) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n;
  Objective obj;
  obj.kind = kind;
  obj.n = 1;  // set_weights reads n (cost resolution); the rows below do not depend on it
  obj.set_weights(0.7, 1.3);
  for (int trial = 0; trial < 100; ++trial) {
    double F[9];
    for (double& v : F) v = n(rng);
    Objective::State x;
    obj.init_state(F, x);
    const double m[4] = {n(rng), n(rng), n(rng), n(rng)};
    double row[7];
    lmhls::stream_match_row(x.U, x.V, x.s, kind, obj.w1, obj.w2, obj.iw1, obj.iw2, m[0], m[1], m[2], m[3], row);
    for (int j = 0; j < 7; ++j) {
      const double step = 1e-6;
      double h[7] = {};
      Objective::State xp, xm;
      h[j] = step;
      obj.retract(x, h, xp);
      h[j] = -step;
      obj.retract(x, h, xm);
      const double numeric = (residual_at(obj, xp, m) - residual_at(obj, xm, m)) / (2 * step);
      EXPECT_NEAR(row[j], numeric, 1e-6 * (1 + std::abs(numeric))) << "param " << j << " trial " << trial;
    }
  }
}

TEST(StreamJacobian, SymmetricMatchesCentralDifferences) { check_kind(lmhls::RfmResidual::kSymmetric); }
TEST(StreamJacobian, SampsonMatchesCentralDifferences) { check_kind(lmhls::RfmResidual::kSampson); }

TEST(StreamState, RetractionKeepsOrthogonality) {
  Objective obj;
  double F[9] = {1, 2, 3, 4, 5, 6, 7, 8, 10};
  Objective::State x, y;
  obj.init_state(F, x);
  const double h[7] = {0.3, -0.2, 0.1, 0.5, 0.05, -0.4, 0.01};
  obj.retract(x, h, y);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double uu = 0, vv = 0;
      for (int r = 0; r < 3; ++r) {
        uu += y.U[r][a] * y.U[r][b];
        vv += y.V[r][a] * y.V[r][b];
      }
      EXPECT_NEAR(uu, a == b, 1e-14);
      EXPECT_NEAR(vv, a == b, 1e-14);
    }
}

}  // namespace
