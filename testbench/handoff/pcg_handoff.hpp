// Vendor-style C-simulation testbench of the reduced-solve tops (hls/tops/sba_pcg_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     m cameras, the tiles (pair_cam, (j, k) with j <= k in pair order; diag_pair, each camera's
//                 diagonal tile), S (81 per tile, row-major) and e (9 per camera), exact in float; the
//                 stopping rules (tolerance 1e-4 in float, 1e-10 in double, 200 iterations, no model test).
//   expected.txt  x_ref: x* = S^-1 e by Cholesky in long double; lambda_min and lambda_max of S, and
//                 block_lambda_min, the smallest eigenvalue of the diagonal tiles.
//
// Checks. The top stops when its RECURRENCE residual r_k satisfies |r_k| <= tol |e|; what is checked is the
// TRUE residual of the x it returns, |e - S x| / |e| computed here in long double from the scalars the top
// saw. u = unit roundoff of the top's scalar, gamma_n = n u / (1 - n u), norms 2-norms; to first order in u.
//  * Gap f = (e - S x) - r. One CG step x += alpha p, r -= alpha q with q = fl(S p) adds to f
//      -S xi (|xi| <= gamma_2 (|x_i| + |alpha p_i|), the x update's roundings),
//      +alpha eta (|eta| <= gamma_d |S| |p_i|, the product's: each product passes a multiply, a 9-term tree of
//       depth 4 or the rotating lanes (ceil(9 / L) adds and ceil(log2 L) fold levels, 5 for L = 4 or 5),
//       the add into q and at most T - 1 later adds of other tiles, T the most tiles that touch one camera:
//       at most 6 + T roundings, d = 7 + T),
//      -zeta (|zeta| <= gamma_2 (|r_i| + |alpha q_i|), the r update's).
//    A residual replacement (every 10th iteration, r = fl(e - fl(S x))) resets f to at most
//    gamma_(d+1) (|S| |x| + |e|). So after k iterations, K = k mod 10 steps past the last replacement (none
//    and f_0 = 0 below 10: r_0 = e, x_0 = 0 exactly),
//      |f| <= [k >= 10] gamma_(d+1) (s X + |e|) + K (gamma_2 (2 lambda_max X + 3 R) + gamma_d s X),
//    with s = max row sum of |S| (>= || |S| ||_2), and bounds on the iterates from exact-arithmetic PCG from
//    x_0 = 0: |x_i|_M grows monotonically to |x*|_M (M = blockdiag(S_jj); Hestenes & Stiefel's theorem for
//    CG on M^-1/2 S M^-1/2), and so does every step's |alpha p_i|_M <= |x_{i+1}|_M, hence both are at most
//    X = |x*|_M / sqrt(block_lambda_min); the S-norm error is monotone, so |r_i| <= sqrt(lambda_max)
//    |x* - x_i|_S <= R = sqrt(lambda_max e.x*) and |alpha q_i| <= |r_i| + |r_{i+1}| <= 2R.
//  * The stopping test is on computed norms (dot products of 9m terms, a square root, tol * |e|):
//    |r_k| <= tol |e| (1 + 2 gamma_(9m+3)).
//  So |e - S x| / |e| <= B = tol (1 + 2 gamma_(9m+3)) + 2 |f| / |e| (the check's own long-double sums add
//  about 2^-64 s |x|, negligible): the factor 2 is the margin for what the first-order bound leaves out
//  (second-order terms, exact arithmetic's monotonicity holding only approximately in rounding, the computed
//  blocks M^-1 being approximate inverses). And since x - x* = -S^-1 (e - S x) and |x*| >= |e| / lambda_max,
//  |x - x*| / |x*| <= kappa(S) B, plus the reference's own error (its rounding to double, 2^-53, and
//  Cholesky's kappa (9m + 1) 2^-64, both allowed twice). On the golden problem (T = 9, X = 5 |x*|) B is
//  2.5e-4 in float (21 iterations: the allowance exceeds the tolerance, X and s being worst cases) and
//  1.014e-10 in double (59 iterations).
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/pcg_solve_packed.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// PairDepth .. ReportDepth: the m_axi depths of the top's bundles; every argument array is exactly its
// bundle's depth long, as a co-simulation requires. The object holds the arrays (the S tiles alone are
// up to 1.4 GiB of BSS, of which the golden problem touches a few pages): make it static.
template <class T, int MaxCameras, int MaxPairs, int PairDepth, int DiagDepth, int SDepth, int EDepth, int MinvDepth,
          int XDepth, int ReportDepth>
struct PcgHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::PcgWords<T> Wd;
  static_assert(PairDepth >= 2 * MaxPairs && DiagDepth >= MaxCameras && SDepth >= MaxPairs * Wd::kTile,
                "pair, diagonal and S bundle depths");
  static_assert(EDepth >= MaxCameras * Wd::kCamera && MinvDepth >= MaxCameras * Wd::kTile &&
                    XDepth >= MaxCameras * Wd::kCamera && ReportDepth >= Wd::kReport,
                "e, block, delta_a and report bundle depths");

  explicit PcgHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int m = 0, num_pairs = 0, max_iterations = 0;
  T tolerance = 0, model_tolerance = 0;
  int pair_cam[PairDepth], diag_pair[DiagDepth];
  Word s[SDepth], e[EDepth], minv[MinvDepth], x[XDepth];
  double report[ReportDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double md = 0, pd = 0, told = 0, itd = 0, mtd = 0;
    if (!in_.scalar("m", md) || !in_.scalar("num_pairs", pd) || !in_.scalar("tolerance", told) ||
        !in_.scalar("max_iterations", itd) || !in_.scalar("model_tolerance", mtd) ||
        !out_.scalar("lambda_min", lambda_min_) || !out_.scalar("lambda_max", lambda_max_) ||
        !out_.scalar("block_lambda_min", block_lambda_min_))
      return false;
    m = static_cast<int>(md);
    num_pairs = static_cast<int>(pd);
    max_iterations = static_cast<int>(itd);
    tolerance = static_cast<T>(told);
    model_tolerance = static_cast<T>(mtd);
    if (m < 1 || m > MaxCameras || num_pairs < m || num_pairs > MaxPairs || max_iterations < 1 ||
        !(lambda_min_ > 0) || !(block_lambda_min_ > 0)) {
      verdict.check(false, "golden sizes fit the top", fmt("m %g, %g tiles, %g iterations", md, pd, itd));
      return false;
    }
    const std::vector<double>* pc = in_.get("pair_cam", 2L * num_pairs);
    const std::vector<double>* dp = in_.get("diag_pair", m);
    const std::vector<double>* sv = in_.get("s", 81L * num_pairs);
    const std::vector<double>* ev = in_.get("e", 9L * m);
    ref_ = out_.get("x_ref", 9L * m);
    if (!pc || !dp || !sv || !ev || !ref_) return false;
    for (int t = 0; t < num_pairs; ++t) {
      pair_cam[2 * t] = static_cast<int>((*pc)[2 * t]);
      pair_cam[2 * t + 1] = static_cast<int>((*pc)[2 * t + 1]);
      if (!(0 <= pair_cam[2 * t] && pair_cam[2 * t] <= pair_cam[2 * t + 1] && pair_cam[2 * t + 1] < m)) {
        verdict.check(false, "golden pairs j <= k < m", "tile " + std::to_string(t));
        return false;
      }
    }
    for (int j = 0; j < m; ++j) {
      diag_pair[j] = static_cast<int>((*dp)[j]);
      if (diag_pair[j] < 0 || diag_pair[j] >= num_pairs || pair_cam[2 * diag_pair[j]] != j ||
          pair_cam[2 * diag_pair[j] + 1] != j) {
        verdict.check(false, "golden diagonal tiles named", "camera " + std::to_string(j));
        return false;
      }
    }
    s_.assign(sv->begin(), sv->end());  // converted to T once: the values the top sees
    e_.assign(ev->begin(), ev->end());
    lmhls::sba::pack_blocks<T, 81, MaxPairs>(num_pairs, s_.data(), s);
    lmhls::sba::pack_blocks<T, 9, MaxCameras>(m, e_.data(), e);
    fill_output_sentinel(minv, MinvDepth);
    fill_output_sentinel(x, XDepth);
    for (int w = 0; w < ReportDepth; ++w) report[w] = kOutputSentinel;
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    typedef long double L;
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    const int k = static_cast<int>(report[0]);
    const bool converged = report[2] == 1.0;
    verdict.check(converged, "converged (the recurrence residual within the tolerance)",
                  fmt("converged %g, reported relative residual %.3g, tolerance %.3g", report[2], report[1],
                      static_cast<double>(tolerance)));
    verdict.check(report[0] == k && k >= 1 && k <= max_iterations, "iterations within [1, max_iterations]",
                  fmt("%g iterations of at most %g", report[0], max_iterations));
    verdict.check(k > lmhls::sba::kPcgResidualResetPeriod, "the solve ran past a residual replacement",
                  fmt("%g iterations, a replacement every %g", k, lmhls::sba::kPcgResidualResetPeriod));

    // The true residual of the returned x and the quantities of the bound (header comment), in long double.
    const int n = 9 * m;
    std::vector<T> got(static_cast<std::size_t>(n));
    lmhls::sba::unpack_blocks<T, 9, MaxCameras>(m, x, got.data());
    std::vector<L> res(e_.begin(), e_.end()), row_abs(static_cast<std::size_t>(n), 0.0L);
    std::vector<int> tiles_of(static_cast<std::size_t>(m), 0);
    L x_m2 = 0;  // |x*|_M^2
    for (int t = 0; t < num_pairs; ++t) {
      const int j = pair_cam[2 * t], kc = pair_cam[2 * t + 1];
      ++tiles_of[j];
      if (kc != j) ++tiles_of[kc];
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 9; ++c) {
          const L v = s_[81L * t + 9 * r + c];
          res[9 * j + r] -= v * static_cast<L>(got[9 * kc + c]);
          row_abs[9 * j + r] += std::fabs(v);
          if (kc != j) {
            res[9 * kc + c] -= v * static_cast<L>(got[9 * j + r]);
            row_abs[9 * kc + c] += std::fabs(v);
          } else {
            x_m2 += static_cast<L>((*ref_)[9 * j + r]) * v * static_cast<L>((*ref_)[9 * j + c]);
          }
        }
    }
    L e_norm = 0, res_norm = 0, xs_norm = 0, err_norm = 0, e_dot_x = 0, s_abs = 0;
    int t_max = 0;
    for (int j = 0; j < m; ++j) t_max = tiles_of[j] > t_max ? tiles_of[j] : t_max;
    for (int i = 0; i < n; ++i) {
      const L xs = (*ref_)[i], dx = static_cast<L>(got[i]) - xs;
      e_norm += static_cast<L>(e_[i]) * e_[i];
      res_norm += res[i] * res[i];
      xs_norm += xs * xs;
      err_norm += dx * dx;
      e_dot_x += static_cast<L>(e_[i]) * xs;
      s_abs = row_abs[i] > s_abs ? row_abs[i] : s_abs;
    }
    e_norm = std::sqrt(e_norm);
    const double rel_res = static_cast<double>(std::sqrt(res_norm) / e_norm);
    const double rel_err = static_cast<double>(std::sqrt(err_norm / xs_norm));

    const double u = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    auto gamma = [u](double count) { return count * u / (1 - count * u); };
    const double d = 7.0 + t_max;
    const double X = static_cast<double>(std::sqrt(x_m2)) / std::sqrt(block_lambda_min_);
    const double R = std::sqrt(lambda_max_ * static_cast<double>(e_dot_x));
    const double sa = static_cast<double>(s_abs), en = static_cast<double>(e_norm);
    const double reset_gap = k >= lmhls::sba::kPcgResidualResetPeriod ? gamma(d + 1) * (sa * X + en) : 0.0;
    const double step_gap = gamma(2) * (2 * lambda_max_ * X + 3 * R) + gamma(d) * sa * X;
    const double gap = reset_gap + (k % lmhls::sba::kPcgResidualResetPeriod) * step_gap;
    const double bound = static_cast<double>(tolerance) * (1 + 2 * gamma(n + 3.0)) + 2 * gap / en;
    verdict.check(rel_res <= bound, "true relative residual |e - S x| / |e| within tolerance + rounding allowance",
                  fmt("%.4g, bound %.4g (tolerance %.3g)", rel_res, bound, static_cast<double>(tolerance)) +
                      fmt(", error/bound %.3g", rel_res / bound));
    const double kappa = lambda_max_ / lambda_min_;
    const double x_bound = kappa * bound + 2 * (std::ldexp(1.0, -53) + kappa * (n + 1) * std::ldexp(1.0, -64));
    verdict.check(rel_err <= x_bound, "|x - x*| / |x*| within kappa(S) times the residual bound",
                  fmt("%.4g, bound %.4g (kappa %.4g)", rel_err, x_bound, kappa) +
                      fmt(", error/bound %.3g", rel_err / x_bound));

    long padding = 0;
    for (int j = 0; j < m; ++j)
      for (int r = 9; r < Wd::kCamera * Word::kLanes; ++r)
        if (!(x[Wd::kCamera * j + r / Word::kLanes].v[r % Word::kLanes] == T(0))) ++padding;
    long block_padding = 0;
    for (int j = 0; j < m; ++j)
      for (int r = 81; r < Wd::kTile * Word::kLanes; ++r)
        if (!(minv[Wd::kTile * j + r / Word::kLanes].v[r % Word::kLanes] == T(0))) ++block_padding;
    check_output_words(verdict, block_padding, minv, static_cast<long>(Wd::kTile) * m, MinvDepth,
                       "the Schur-Jacobi blocks");
    return finish_output_checks(verdict, padding, x, static_cast<long>(Wd::kCamera) * m, XDepth, "delta_a", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* ref_ = nullptr;
  double lambda_min_ = 0, lambda_max_ = 0, block_lambda_min_ = 0;
  std::vector<T> s_, e_;
};

}  // namespace handoff
}  // namespace lmhls
