// Objective of the seed architecture (seed §IV.3, Fig. 9): x in R^9 holds F row-major (eq. 7); each
// evaluation applies the rank-2 correction (SVD) and then the residual operator to every match.
//
// Scale gauge: every residual is homogeneous of degree 0 in F, so J has the direction x itself in its
// null space. As in the seed (J is m x 8), one entry is frozen: the entry of largest magnitude of the
// initial F, scaled to +-1, so the free parameters are the other 8 and the frozen one can never pass
// through zero. (The correction adds one more flat direction, the smallest singular value, which the
// damping mu I keeps out of the steps: g has no component along it.)
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/rfm/rfm_traits.hpp"
#include "hls/rfm/rfm_correction.hpp"
#include "hls/rfm/rfm_match_buffer.hpp"
#include "hls/rfm/rfm_residual.hpp"

namespace lmhls {

template <class T, int MaxMatches, class Traits = RfmTraits<T>>
struct RfmSeedObjective {
  using Scalar = T;
  static constexpr int kParams = 8;
  static constexpr int kMaxResiduals = MaxMatches;
  static constexpr bool kFusedNormalEquations = false;
  static constexpr bool kPrecisionStop = false;  // the seed's stop test (stage8_stop.hpp)
  static constexpr int Lanes = Traits::kLanes;
  static constexpr int kMatchII = Traits::kMatchII;

  struct State {
    T x[9];
  };

  using Buffer = RfmMatchBuffer<T, MaxMatches, RfmMatchWord<T>::kMatchesPerWord>;
  Buffer m;  // x1 y1 x2 y2 (one array each), normalised coordinates
  int n;
  int gauge;  // index of the frozen entry
  RfmResidual kind;
  T w1, w2;

  void set_weights(const T& a, const T& b) {
    w1 = a;
    w2 = b;
  }

  int residual_count() const { return n; }
  int ambient_index(int k) const { return k < gauge ? k : k + 1; }

  // Scales F so that its largest-magnitude entry is +-1 and freezes that entry.
  void init_state(const T F[9], State& x) {
    gauge = 0;
  SeedGaugeSearch:
    for (int k = 1; k < 9; ++k)
      if (hls_abs(F[k]) > hls_abs(F[gauge])) gauge = k;
    const T inv = T(1) / hls_abs(F[gauge]);
  SeedGaugeScale:
    for (int k = 0; k < 9; ++k) x.x[k] = F[k] * inv;
  }

  bool state_is_finite(const State& x) const {
    bool ok = true;
  SeedFiniteCheck:
    for (int k = 0; k < 9; ++k) ok = ok && hls_isfinite(x.x[k]);
    return ok;
  }

  T state_norm(const State& x) const {
    T s = T(0);
  SeedStateNorm:
    for (int k = 0; k < 9; ++k) s = s + x.x[k] * x.x[k];
    return hls_sqrt(s);
  }

  T parameter(const State& x, int k) const { return x.x[ambient_index(k)]; }

  void perturb(const State& x, int k, const T& delta, State& out) const {
    out = x;
    out.x[ambient_index(k)] = x.x[ambient_index(k)] + delta;
  }

  void retract(const State& x, const T h[kParams], State& out) const {
    out = x;
  SeedRetract:
    for (int k = 0; k < kParams; ++k) out.x[ambient_index(k)] = x.x[ambient_index(k)] + h[k];
  }

  // F' = rank-2 correction of the state, the matrix every residual uses.
  void corrected(const State& x, T Fc[3][3]) const {
    T X[3][3];
  SeedUnpack:
    for (int k = 0; k < 9; ++k) X[k / 3][k % 3] = x.x[k];
    rank2_correction(X, Fc);
  }

  // Function block (seed Fig. 9): correction operator, then the residual operator over the matches.
  void residuals(const State& x, T f[MaxMatches]) const {
    T Fc[3][3];
    corrected(x, Fc);
  SeedResiduals:
    for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=MaxMatches
#pragma HLS PIPELINE II=kMatchII
      const EpipolarTerms<T> t = epipolar_terms(Fc, m.x1[i], m.y1[i], m.x2[i], m.y2[i]);
      f[i] = epipolar_residual(kind, t, w1, w2);
    }
  }

  void output(const State& x, T F_out[9]) const {
    T Fc[3][3];
    corrected(x, Fc);
  SeedOutput:
    for (int k = 0; k < 9; ++k) F_out[k] = Fc[k / 3][k % 3];
  }
};

}  // namespace lmhls
