// Objective of the stream architecture: orthonormal representation (Bartoli & Sturm, "Nonlinear
// estimation of the fundamental matrix with minimal parameters", PAMI 2004) with an analytic Jacobian,
// evaluated in one fused, fully pipelined pass over the matches.
//
// State: F = U diag(1, s, 0) V^T with U, V orthogonal and s = sigma2/sigma1, 7 degrees of freedom; F has
// rank 2 by construction, so no SVD is needed in the residual. Update (the core's "x + h"):
//   U <- U R(a),  V <- V R(b),  s <- s + c,    h = (a, b, c),
// R(w) the Cayley rotation R = I + 2/(1 + |w/2|^2) ([w/2]x + [w/2]x^2): orthogonal exactly, equal to
// exp([w]x) to first order, and free of trigonometric functions.
//
// Derivatives at h = 0. With p = V^T m1, q = U^T m2, D = diag(1, s, 0), Dp = (p0, s p1, 0),
// Dq = (q0, s q1, 0):
//   l2 = F m1 = U Dp,  l1 = F^T m2 = V Dq,  r = q^T D p = q0 p0 + s q1 p1,
//   dF/da_k = U [e_k]x D V^T  ->  dr/da = Dp x q,   dl2/da_k = U (e_k x Dp),   dl1/da_k = -V D (e_k x q)
//   dF/db_k = -U D [e_k]x V^T ->  dr/db = Dq x p,   dl2/db_k = -U D (e_k x p), dl1/db_k = V (e_k x Dq)
//   dF/dc   = U E22 V^T       ->  dr/dc = q1 p1,    dl2/dc = U e1 p1,          dl1/dc = V e1 q1
// and the chain rule through the residual of rfm_residual.hpp (n_k = l_kx^2 + l_ky^2):
//   symmetric: f = r sqrt(S), S = w1/n1 + w2/n2,  df = dr sqrt(S) - r (w1 dn1/n1^2 + w2 dn2/n2^2) / (2 sqrt(S))
//   Sampson:   f = r / sqrt(T), T = n1/w1 + n2/w2, df = dr / sqrt(T) - r (dn1/w1 + dn2/w2) / (2 T sqrt(T))
// Row i of J then feeds the L-lane accumulators of A = J^T W J (upper triangle) and g = J^T W f in the
// same clock, so the whole of stages 1, 4 and 5 is one pass at II = 1.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/common/robust_loss.hpp"
#include "hls/rfm/rfm_traits.hpp"
#include "hls/linalg/svd3x3_jacobi.hpp"
#include "hls/lm/stage8_stop.hpp"
#include "hls/rfm/rfm_match_buffer.hpp"
#include "hls/rfm/rfm_residual.hpp"

namespace lmhls {

constexpr int kStreamParams = 7;
constexpr int kStreamUpper = kStreamParams * (kStreamParams + 1) / 2;
// Accumulators of the fused pass: A's upper triangle (row-major), then g, then the cost.
constexpr int kStreamGradient = kStreamUpper;
constexpr int kStreamCost = kStreamUpper + kStreamParams;
constexpr int kStreamSums = kStreamCost + 1;

// Residual and Jacobian row of one match: the body of the fused pass (also used by tests and the
// operator-count model).
template <class T>
inline T stream_match_row(const T U[3][3], const T V[3][3], const T& s, RfmResidual kind, const T& w1,
                          const T& w2, const T& iw1, const T& iw2, const T& x1, const T& y1, const T& x2,
                          const T& y2, T row[kStreamParams]) {
  // p = V^T m1, q = U^T m2.
  T p[3], q[3];
StreamProject:
#pragma GCC unroll 7
  for (int k = 0; k < 3; ++k) {
#pragma HLS UNROLL
    p[k] = V[0][k] * x1 + V[1][k] * y1 + V[2][k];
    q[k] = U[0][k] * x2 + U[1][k] * y2 + U[2][k];
  }
  const T dp1 = s * p[1];
  const T dq1 = s * q[1];
  // Epipolar lines (x, y components) and algebraic residual.
  const T l2x = U[0][0] * p[0] + U[0][1] * dp1;
  const T l2y = U[1][0] * p[0] + U[1][1] * dp1;
  const T l1x = V[0][0] * q[0] + V[0][1] * dq1;
  const T l1y = V[1][0] * q[0] + V[1][1] * dq1;
  const T r = q[0] * p[0] + q[1] * dp1;

  // Derivatives of r, l2 = (l2x, l2y), l1 = (l1x, l1y) along the 7 parameters (see the derivation).
  // d2[c][j] = d l2_c / d theta_j and d1[c][j] = d l1_c / d theta_j for the x (c = 0) and y (c = 1) components.
  T dr[kStreamParams], d2[2][kStreamParams], d1[2][kStreamParams];
  // a: dr/da = Dp x q with Dp = (p0, dp1, 0).
  dr[0] = dp1 * q[2];
  dr[1] = -p[0] * q[2];
  dr[2] = p[0] * q[1] - dp1 * q[0];
  // b: dr/db = Dq x p with Dq = (q0, dq1, 0).
  dr[3] = dq1 * p[2];
  dr[4] = -q[0] * p[2];
  dr[5] = q[0] * p[1] - dq1 * p[0];
  dr[6] = q[1] * p[1];
StreamLineDerivatives:
#pragma GCC unroll 7
  for (int row_index = 0; row_index < 2; ++row_index) {
#pragma HLS UNROLL
    // dl2/da_k = U (e_k x Dp): e0 x Dp = (0, 0, dp1), e1 x Dp = (0, 0, -p0), e2 x Dp = (-dp1, p0, 0).
    const T u0 = U[row_index][0], u1 = U[row_index][1], u2 = U[row_index][2];
    const T v0 = V[row_index][0], v1 = V[row_index][1], v2 = V[row_index][2];
    const T da0 = u2 * dp1, da1 = -u2 * p[0], da2 = u1 * p[0] - u0 * dp1;
    // dl2/db_k = -U D (e_k x p): D(e0 x p) = (0, -s p2, 0), D(e1 x p) = (p2, 0, 0), D(e2 x p) = (-p1, s p0, 0).
    const T db0 = u1 * (s * p[2]), db1 = -u0 * p[2], db2 = u0 * p[1] - u1 * (s * p[0]);
    const T dc = u1 * p[1];
    // dl1/da_k = -V D (e_k x q): same pattern with (U, p) -> (V, q).
    const T ea0 = v1 * (s * q[2]), ea1 = -v0 * q[2], ea2 = v0 * q[1] - v1 * (s * q[0]);
    // dl1/db_k = V (e_k x Dq): e0 x Dq = (0, 0, dq1), e1 x Dq = (0, 0, -q0), e2 x Dq = (-dq1, q0, 0).
    const T eb0 = v2 * dq1, eb1 = -v2 * q[0], eb2 = v1 * q[0] - v0 * dq1;
    const T ec = v1 * q[1];
    T* e2 = d2[row_index];
    T* e1 = d1[row_index];
    e2[0] = da0; e2[1] = da1; e2[2] = da2; e2[3] = db0; e2[4] = db1; e2[5] = db2; e2[6] = dc;
    e1[0] = ea0; e1[1] = ea1; e1[2] = ea2; e1[3] = eb0; e1[4] = eb1; e1[5] = eb2; e1[6] = ec;
  }

  const T n1 = l1x * l1x + l1y * l1y;
  const T n2 = l2x * l2x + l2y * l2y;
  // Both residuals as one datapath with selects (in an II = 1 pipeline an if/else is built as both arms
  // and a multiplexer anyway; one shared arm is cheaper, and it has no branch, so the C-simulation build
  // vectorises it). With Q = c1 t1 + c2 t2 and rq = 1/sqrt(Q):
  //   symmetric: t_k = 1/n_k, c_k = w_k,    f = r Q rq (= r sqrt(S)),  df/dn_k = -r/2 rq c_k t_k^2
  //   Sampson:   t_k = n_k,   c_k = 1/w_k,  f = r rq   (= r/sqrt(T)),  df/dn_k = -r/2 rq c_k rq^2
  // iw1 = 1/w1, iw2 = 1/w2 are computed once per run by the objective.
  const bool sampson = kind == RfmResidual::kSampson;
  const T inv_product = T(1) / (n1 * n2);  // one reciprocal serves 1/n1 = n2/(n1 n2) and 1/n2
  const T inv_n1 = n2 * inv_product, inv_n2 = n1 * inv_product;
  const T t1 = sampson ? n1 : inv_n1, t2 = sampson ? n2 : inv_n2;
  const T w1v = w1, w2v = w2, iw1v = iw1, iw2v = iw2;  // read both, then select (no conditional load)
  const T c1 = sampson ? iw1v : w1v, c2 = sampson ? iw2v : w2v;
  const T Q = c1 * t1 + c2 * t2;
  const T rq = T(1) / hls_sqrt(Q);
  // Both arms' operators are computed and selected (the hardware has their union; so does the
  // operator count of rfm_cycle_model.hpp).
  const T q_rq = Q * rq, rq2 = rq * rq, inv_n1_2 = inv_n1 * inv_n1, inv_n2_2 = inv_n2 * inv_n2;
  const T root = sampson ? rq : q_rq;
  const T f = r * root;
  const T coef_r = root;
  const T k = T(-0.5) * r * rq;
  const T m1 = sampson ? rq2 : inv_n1_2;
  const T m2 = sampson ? rq2 : inv_n2_2;
  const T coef_n1 = k * c1 * m1;  // df = coef_r dr + coef_n1 dn1 + coef_n2 dn2
  const T coef_n2 = k * c2 * m2;
StreamChainRule:
#pragma GCC unroll 7
  for (int j = 0; j < kStreamParams; ++j) {
#pragma HLS UNROLL
    const T dn1 = T(2) * (l1x * d1[0][j] + l1y * d1[1][j]);
    const T dn2 = T(2) * (l2x * d2[0][j] + l2y * d2[1][j]);
    row[j] = coef_r * dr[j] + coef_n1 * dn1 + coef_n2 * dn2;
  }
  return f;
}

// Cayley rotation R(w) = I + 2/(1 + |u|^2) ([u]x + [u]x^2), u = w/2; right-multiplied onto Q.
template <class T>
inline void rotate_right_cayley(const T Q[3][3], const T w[3], T out[3][3]) {
  const T u0 = w[0] * T(0.5), u1 = w[1] * T(0.5), u2 = w[2] * T(0.5);
  const T k = T(2) / (T(1) + u0 * u0 + u1 * u1 + u2 * u2);
  // [u]x^2 = u u^T - |u|^2 I.
  const T uu = u0 * u0 + u1 * u1 + u2 * u2;
  const T R[3][3] = {
      {T(1) + k * (u0 * u0 - uu), k * (-u2 + u0 * u1), k * (u1 + u0 * u2)},
      {k * (u2 + u1 * u0), T(1) + k * (u1 * u1 - uu), k * (-u0 + u1 * u2)},
      {k * (-u1 + u2 * u0), k * (u0 + u2 * u1), T(1) + k * (u2 * u2 - uu)},
  };
CayleyRows:
  for (int r = 0; r < 3; ++r) {
  CayleyColumns:
    for (int c = 0; c < 3; ++c) {
#pragma HLS UNROLL
      out[r][c] = Q[r][0] * R[0][c] + Q[r][1] * R[1][c] + Q[r][2] * R[2][c];
    }
  }
}

// One clock of the fused pass: residual and Jacobian row of a match, its IRLS weight, and its
// contributions to A (upper triangle), g and the cost, added into lane `lane` of every sum. A match that
// is only padding of the last block (valid == false) adds zeros (a select, not a multiply: a padding row
// that happened to be non-finite could not leak in). Returns f.
//
// The weights and cost terms of every loss are computed and selected, without branches (an II = 1
// pipeline holds every arm anyway, and straight-line code vectorises in C-simulation). They are rho and
// w = rho' of hls/common/robust_loss.hpp written for this datapath (|f| for sqrt(s), one divider for both
// weights), so their roundings are the fused pass's own:
//   none:   w = 1,                              rho = s
//   Huber:  w = 1 if s <= c^2, else c / |f|,    rho = s if s <= c^2, else 2 c |f| - c^2   (sqrt(s) = |f|)
//   Cauchy: w = 1 / (1 + s / c^2),              rho = c^2 log(1 + s / c^2): the logarithm is taken in a
//           second loop over the stored residuals (cauchy_cost), so the pass itself calls no library
//           function; its cost term here is 0.
template <class T, int Lanes>
inline T stream_accumulate_match(const T U[3][3], const T V[3][3], const T& s, RfmResidual kind, const T& w1,
                                 const T& w2, const T& iw1, const T& iw2, const T& x1, const T& y1,
                                 const T& x2, const T& y2, bool valid, RobustLoss loss, const T& scale,
                                 int lane, T acc[kStreamSums][Lanes]) {
  T row[kStreamParams];
  const T fi = stream_match_row(U, V, s, kind, w1, w2, iw1, iw2, x1, y1, x2, y2, row);
  const T s2 = fi * fi;
  const T af = hls_abs(fi);
  const T c2 = scale * scale;
  const T inv_c = T(1) / scale;  // a run constant: hoisted out of the loop
  const bool inside = s2 <= c2;
  const T huber_rho = T(2) * scale * af - c2;
  const bool huber = loss == RobustLoss::kHuber, cauchy = loss == RobustLoss::kCauchy;
  // One divider serves both weights: Huber c / |f| = 1 / (|f| / c), Cauchy 1 / (1 + s / c^2).
  const T den = cauchy ? T(T(1) + s2 * inv_c * inv_c) : (huber && !inside) ? T(af * inv_c) : T(1);
  const T w = T(1) / den;
  const T cost_term = cauchy ? T(0) : (huber && !inside) ? huber_rho : s2;
  acc[kStreamCost][lane] = acc[kStreamCost][lane] + (valid ? cost_term : T(0));
  int k = 0;
StreamOuterRows:
#pragma GCC unroll 7
  for (int r = 0; r < kStreamParams; ++r) {
#pragma HLS UNROLL
    const T wr = w * row[r];
    const T gr = wr * fi;
    acc[kStreamGradient + r][lane] = acc[kStreamGradient + r][lane] + (valid ? gr : T(0));
  StreamOuterColumns:
#pragma GCC unroll 7
    for (int c = r; c < kStreamParams; ++c) {
#pragma HLS UNROLL
      const T a = wr * row[c];
      acc[k][lane] = acc[k][lane] + (valid ? a : T(0));
      ++k;
    }
  }
  return fi;
}

template <class T, int MaxMatches, class Traits = RfmTraits<T>>
struct RfmStreamObjective {
  using Scalar = T;
  static constexpr int kParams = kStreamParams;
  static constexpr int kMaxResiduals = MaxMatches;
  static constexpr bool kFusedNormalEquations = true;
  static constexpr bool kPrecisionStop = true;  // stop at the working precision (stage8_stop.hpp)
  static constexpr int Lanes = Traits::kPassLanes;
  static constexpr int kMatchII = Traits::kMatchII;
  static_assert(Lanes >= FpuStructure<typename Traits::Fpu>::kAccumulatorLanes,
                "a lane of the fused pass is updated once a block: the block must span the adder latency");
  // The fused pass's and the Cauchy pass's block loops: Lanes matches a trip, kMatchII clocks each.
  static constexpr int kBlockII = Lanes * kMatchII;
  static_assert(Lanes % RfmMatchWord<T>::kMatchesPerWord == 0, "a block of lanes holds whole match words");
  using Buffer = RfmMatchBuffer<T, MaxMatches, Lanes>;
  static constexpr int kMaxBlocks = Buffer::kPadded / Lanes;

  struct State {
    T U[3][3];
    T V[3][3];
    T s;
  };

  Buffer m;  // one array per coordinate, padded to whole blocks of lanes
  T residual[Buffer::kPadded];  // f_i of the last fused pass (read by cauchy_cost)
  int n;
  RfmResidual kind;
  T w1, w2;
  T iw1, iw2;  // 1/w1, 1/w2 (Sampson); set by set_weights
  T sqrt_n;    // sqrt(n), for cost_resolution; set by set_weights

  // Once per run, after n is set.
  void set_weights(const T& a, const T& b) {
    w1 = a;
    w2 = b;
    iw1 = T(1) / a;
    iw2 = T(1) / b;
    sqrt_n = hls_sqrt(T(n));
  }

  int residual_count() const { return n; }

  // F = U diag(s1, s2, s3) V^T  ->  U, V, s = s2 / s1 (the scale s1 is a gauge and is dropped).
  void init_state(const T F[9], State& x) const {
    T X[3][3];
  StreamUnpack:
    for (int k = 0; k < 9; ++k) X[k / 3][k % 3] = F[k];
    Svd3<T> svd;
    svd3x3_jacobi(X, svd);
    svd3x3_left_vectors(svd, x.U);
  StreamInitV:
    for (int r = 0; r < 3; ++r)
    StreamInitVColumns:
      for (int c = 0; c < 3; ++c) x.V[r][c] = svd.V[r][c];
    x.s = svd.sigma[1] / svd.sigma[0];
  }

  bool state_is_finite(const State& x) const {
    bool ok = hls_isfinite(x.s);
  StreamFinite:
    for (int k = 0; k < 9; ++k) ok = ok && hls_isfinite(x.U[k / 3][k % 3]) && hls_isfinite(x.V[k / 3][k % 3]);
    return ok;
  }

  // |x| of the stop test: the Frobenius norm of (U, V, s), i.e. sqrt(6 + s^2) for orthogonal U, V.
  T state_norm(const State& x) const { return hls_sqrt(T(6) + x.s * x.s); }

  // delta_C of stage8_stop.hpp: u (40 sqrt((w1 + w2) C) + 4 sqrt(n) C).
  T cost_resolution(const T& cost) const {
    const T u = unit_roundoff<T>();
    return u * (T(40) * hls_sqrt(T((w1 + w2) * cost)) + T(4) * sqrt_n * cost);
  }

  void retract(const State& x, const T h[kParams], State& out) const {
    rotate_right_cayley(x.U, h, out.U);
    rotate_right_cayley(x.V, h + 3, out.V);
    out.s = x.s + h[6];
  }

  void residuals(const State& x, T f[MaxMatches]) const {
    T row[kParams];
  StreamResiduals:
    for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=MaxMatches
#pragma HLS PIPELINE II=kMatchII
      f[i] = stream_match_row(x.U, x.V, x.s, kind, w1, w2, iw1, iw2, m.x1[i], m.y1[i], m.x2[i], m.y2[i], row);
    }
  }

  // The fused pass: cost = sum rho(f^2), A = J^T W J and g = J^T W f at x, one match per clock.
  //
  // Match i enters lane i mod Lanes of every sum (latency-hiding partial sums, hls/common/accumulator.hpp),
  // written as blocks of Lanes matches: block b, lane j is match b Lanes + j. The block loop is the
  // pipeline, at II = Lanes x kMatchII (kBlockII), and the lane loop is unrolled, so each copy of the
  // datapath adds into lanes whose index is a constant (static lanes: no run-time lane multiplexer on the
  // adders' feedback path, AMD AR 62859, and no DEPENDENCE pragma), and lane j's next update is one block
  // later, Lanes x kMatchII >= the adder latency clocks (static_assert above). The copies share operators
  // kBlockII ways, as the loop at II = kMatchII shares them kMatchII ways, so the datapath and the match
  // rate are those of one match per kMatchII clocks: copy j starts j kMatchII clocks into the block, and
  // the loop takes depth + kMatchII (padded - 1) clocks, the figure rfm_cycle_model.hpp prices. In
  // C-simulation the lane loop runs over consecutive entries of each coordinate array and of each sum's
  // lanes, which the compiler turns into SIMD code (Lanes is a multiple of the SIMD width, see
  // rfm_traits.hpp).
  // The residuals go to the objective's own padded buffer (the Cauchy cost reads them; the LM core's
  // f is not needed on the fused path, lm_core.hpp).
  T residuals_and_normal_equations(const State& x, T[MaxMatches], RobustLoss loss, const T& scale,
                                   T A[kParams][kParams], T g[kParams]) {
    T acc[kStreamSums][Lanes];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    clear_lanes<T, Lanes, kStreamSums>(acc);  // kStreamSums x Lanes registers, indexed [sum][lane]
    const int blocks = (n + Lanes - 1) / Lanes;
    // Run constants as locals: one register each in hardware, and loop-invariant values (not loads
    // through `this`) for the C-simulation compiler.
    const RfmResidual kd = kind;
    const T a1 = w1, a2 = w2, b1 = iw1, b2 = iw2, sc = scale;
  StreamFusedBlocks:
    for (int b = 0; b < blocks; ++b) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kMaxBlocks
#pragma HLS PIPELINE II=kBlockII
    StreamFusedPass:
      for (int j = 0; j < Lanes; ++j) {
#pragma HLS UNROLL
        const int i = b * Lanes + j;
        residual[i] = stream_accumulate_match<T, Lanes>(x.U, x.V, x.s, kd, a1, a2, b1, b2, m.x1[i], m.y1[i],
                                                        m.x2[i], m.y2[i], i < n, loss, sc, j, acc);
      }
    }
    // The lanes of the kStreamSums sums are folded by one adder tree (Lanes - 1 adders), a sum per clock:
    // kStreamSums clocks plus the tree's depth (rfm_cycle_model.hpp prices this loop as written).
    T sums[kStreamSums];
#pragma HLS ARRAY_PARTITION variable=sums complete
  StreamReduceSums:
    for (int k = 0; k < kStreamSums; ++k) {
#pragma HLS PIPELINE II=1
      sums[k] = tree_reduce<T, Lanes>(acc[k]);
    }
    int k = 0;
  StreamUnpackRows:
    for (int r = 0; r < kParams; ++r) {
      g[r] = sums[kStreamGradient + r];
    StreamUnpackColumns:
      for (int c = r; c < kParams; ++c) {
#pragma HLS PIPELINE II=1
        A[r][c] = sums[k];
        A[c][r] = sums[k];
        ++k;
      }
    }
    const T cost = sums[kStreamCost];
    return loss == RobustLoss::kCauchy ? cauchy_cost(scale) : cost;
  }

  // rho(f_i^2) of the Cauchy loss for the residuals of the last pass.
  struct CauchyTerm {
    const T* residual;
    T scale;
    T operator()(int i) const { return robust_rho(RobustLoss::kCauchy, T(residual[i] * residual[i]), scale); }
  };

  // sum_i c^2 log(1 + f_i^2 / c^2) over the residuals of the last pass, in static lanes by blocks (a block
  // of Lanes matches a trip, as the fused pass), a match every kMatchII clocks: the operators shared
  // kMatchII ways and the clocks rfm_cycle_model.hpp prices.
  T cauchy_cost(const T& scale) const {
    return sum_in_lane_blocks<T, Buffer::kPadded, Lanes, kMatchII>(n, CauchyTerm{residual, scale});
  }

  void output(const State& x, T F_out[9]) const {
  StreamOutput:
    for (int r = 0; r < 3; ++r) {
    StreamOutputColumns:
      for (int c = 0; c < 3; ++c) F_out[r * 3 + c] = x.U[r][0] * x.V[c][0] + x.s * x.U[r][1] * x.V[c][1];
    }
  }
};

}  // namespace lmhls
