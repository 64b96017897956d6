// Vendor-style C-simulation testbench of the SBA S-tile tops (hls/tops/sba_stile_*.cpp).
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     a small synthetic visibility pattern in the layout of hls/sba/sba_layout.hpp: m, the
//                 pair list (pair_cam, pair_ptr, term_y, term_w), U* (m 9x9 blocks), Y and W (9x3 per
//                 observation). It has a camera pair with no common point (so no tile), points seen by
//                 exactly two cameras, and all values exactly representable in float.
//   expected.txt  s_ref: S_jk = delta_jk U*_j - sum_{i in P_j cap P_k} Y_ij W_ik^T per listed pair, summed
//                 in long double (unit roundoff 2^-64, far below either precision of the tops).
//
// Tolerance, per entry (r, c) of tile p with K_p terms, u = unit roundoff of the top's scalar: the engine
// forms each term's 3-product dot (3 roundings), adds it to one of L lane sums (at most K_p additions),
// folds the lanes (ceil(log2 L) <= 3 for L <= 8) and subtracts from U* (1). The standard bound for a
// sum computed in any order, |fl(sum) - sum| <= gamma_N sum|terms| with gamma_N = N u / (1 - N u), gives
//   |S - s_ref| <= (K_p + 8) u (|U*_rc| delta_jk + sum_t sum_c |Y_t[r,c']| |W_t[c,c']|)   (1 - N u > 0.99)
// which is a worst-case bound, not a fudge factor; the absolute sums are computed here from the inputs.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "testbench/handoff/handoff_common.hpp"

namespace lmhls::handoff {

template <class T>
using SbaTopFn = int (*)(int, int, const int*, const int*, const int*, const int*, const T*, const T*, const T*, T*);

// IdxDepth / BlkDepth: the m_axi depths of the index and block bundles (>= each of their ports' sizes);
// every argument array here is at least as long as its bundle's depth, as a co-simulation requires.
template <class T, int MaxCameras, int MaxObs, int MaxPairs, int MaxTerms, int IdxDepth, int BlkDepth>
int run_sba_handoff(int argc, char** argv, const char* top, SbaTopFn<T> fn) {
  Verdict verdict(top);
  const std::string dir = golden_dir(argc, argv, top);
  GoldenFile in, out;
  if (!in.load(dir + "/input.txt") || !out.load(dir + "/expected.txt")) return verdict.exit_code();
  double md = 0, pd = 0;
  if (!in.scalar("m", md) || !in.scalar("num_pairs", pd)) return verdict.exit_code();
  const int m = static_cast<int>(md), num_pairs = static_cast<int>(pd);
  if (m < 1 || m > MaxCameras || num_pairs < 1 || num_pairs > MaxPairs) {
    verdict.check(false, "golden sizes fit the top", fmt("m %g, pairs %g", md, pd));
    return verdict.exit_code();
  }
  const std::vector<double>* pair_cam = in.get("pair_cam", 2L * num_pairs);
  const std::vector<double>* pair_ptr = in.get("pair_ptr", num_pairs + 1L);
  const std::vector<double>* term_y = in.get("term_y");
  const std::vector<double>* term_w = in.get("term_w");
  const std::vector<double>* ustar = in.get("ustar", 81L * m);
  const std::vector<double>* yv = in.get("y");
  const std::vector<double>* wv = in.get("w");
  const std::vector<double>* s_ref = out.get("s_ref", 81L * num_pairs);
  if (!pair_cam || !pair_ptr || !term_y || !term_w || !ustar || !yv || !wv || !s_ref) return verdict.exit_code();
  const long terms = static_cast<long>(term_y->size()), nobs = static_cast<long>(yv->size() / 27);
  if (static_cast<long>(term_w->size()) != terms || terms > MaxTerms || (*pair_ptr)[num_pairs] != terms ||
      yv->size() != wv->size() || yv->size() % 27 != 0 || nobs > MaxObs) {
    verdict.check(false, "golden layout consistent and within the top's maxima",
                  fmt("%g terms, %g observations", static_cast<double>(terms), static_cast<double>(nobs)));
    return verdict.exit_code();
  }
  for (long t = 0; t < terms; ++t) {
    if ((*term_y)[t] < 0 || (*term_y)[t] >= nobs || (*term_w)[t] < 0 || (*term_w)[t] >= nobs) {
      verdict.check(false, "golden term indices in range", "term " + std::to_string(t));
      return verdict.exit_code();
    }
  }

  // Arguments sized as the m_axi bundle depths say; static so that nothing touches the heap around the call.
  static_assert(IdxDepth >= 2 * MaxPairs && IdxDepth >= MaxPairs + 1 && IdxDepth >= MaxTerms, "index bundle depth");
  static_assert(BlkDepth >= MaxCameras * 81 && BlkDepth >= MaxObs * 27, "block bundle depth");
  static int pc[IdxDepth], pp[IdxDepth], ty[IdxDepth], tw[IdxDepth];
  static T u[BlkDepth], y[BlkDepth], w[BlkDepth], s[MaxPairs * 81];
  for (int k = 0; k < 2 * num_pairs; ++k) pc[k] = static_cast<int>((*pair_cam)[k]);
  for (int k = 0; k <= num_pairs; ++k) pp[k] = static_cast<int>((*pair_ptr)[k]);
  for (long t = 0; t < terms; ++t) {
    ty[t] = static_cast<int>((*term_y)[t]);
    tw[t] = static_cast<int>((*term_w)[t]);
  }
  for (int k = 0; k < 81 * m; ++k) u[k] = static_cast<T>((*ustar)[k]);
  for (long k = 0; k < 27 * nobs; ++k) {
    y[k] = static_cast<T>((*yv)[k]);
    w[k] = static_cast<T>((*wv)[k]);
  }
  // Sentinel: tiles past num_pairs must stay untouched (pairs with no common point are never visited).
  const T sentinel = T(-7.25);
  for (int k = 0; k < MaxPairs * 81; ++k) s[k] = sentinel;

  int status = -1;
  bool counted = false;
  const std::size_t allocations =
      allocations_during([&] { status = fn(m, num_pairs, pc, pp, ty, tw, u, y, w, s); }, counted);
  verdict.check(status == 0, "status ok", "status " + std::to_string(status));

  const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
  double worst_ratio = 0;
  int worst_pair = -1, bad = 0;
  for (int p = 0; p < num_pairs; ++p) {
    const int j = pc[2 * p], k = pc[2 * p + 1];
    const long K = pp[p + 1] - pp[p];
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < 9; ++c) {
        double abs_sum = (j == k) ? std::fabs(static_cast<double>(u[81 * j + 9 * r + c])) : 0.0;
        for (long t = pp[p]; t < pp[p + 1]; ++t)
          for (int q = 0; q < 3; ++q)
            abs_sum += std::fabs(static_cast<double>(y[27L * ty[t] + 3 * r + q])) *
                       std::fabs(static_cast<double>(w[27L * tw[t] + 3 * c + q]));
        const double tol = (static_cast<double>(K) + 8.0) * unit * abs_sum;
        const double err = std::fabs(static_cast<double>(s[81 * p + 9 * r + c]) - (*s_ref)[81L * p + 9 * r + c]);
        if (!(err <= tol)) ++bad;
        const double ratio = tol > 0 ? err / tol : (err > 0 ? 1e300 : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_pair = p;
        }
      }
    }
  }
  verdict.check(bad == 0, "every S tile entry within the rounding bound of the long-double reference",
                std::to_string(bad) + " entries outside; worst error/bound " + fmt("%.3g", worst_ratio) +
                    " in pair " + std::to_string(worst_pair));
  long touched = 0;
  for (int k = 81 * num_pairs; k < MaxPairs * 81; ++k)
    if (!(s[k] == sentinel)) ++touched;
  verdict.check(touched == 0, "no write beyond the listed tiles", std::to_string(touched) + " words written");
  check_no_heap(verdict, allocations, counted);
  return verdict.exit_code();
}

}  // namespace lmhls::handoff
