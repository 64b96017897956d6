// Vendor-style C-simulation testbench of the SBA S-tile tops (hls/tops/sba_stile_*.cpp, packed form).
//
// Co-simulation replaces the DIRECT call of the top in the testbench by the RTL wrapper, so every
// tb_<top>.cpp calls its top by name from main (no function pointer, no lambda); this header only loads,
// packs and checks around that call (SbaHandoff::load, SbaHandoff::finish).
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     a small synthetic visibility pattern in the layout of hls/sba/sba_layout.hpp: m, the
//                 pair list (pair_cam, pair_ptr, term_y, term_w), the damping (mu, damping, lo, hi), U (m
//                 9x9 blocks, undamped: the engine damps them), Y and W (9x3 per observation). It has a
//                 camera pair with no common point (so no tile), points seen by exactly two cameras, and
//                 all values, U* = U damped included, exactly representable in float.
//   expected.txt  s_ref: S_jk = delta_jk U*_j - sum_{i in P_j cap P_k} Y_ij W_ik^T per listed pair, summed
//                 in long double (unit roundoff 2^-64, far below either precision of the tops).
//
// Tolerance, per entry (r, c) of tile p with K_p terms, u = unit roundoff of the top's scalar: the engine
// forms each term's 3-product dot (3 roundings), adds it to one of L lane sums (at most K_p additions),
// folds the lanes (ceil(log2 L) <= 3 for L <= 8) and subtracts from U* (1; U* itself is exact, above). The standard bound for a
// sum computed in any order, |fl(sum) - sum| <= gamma_N sum|terms| with gamma_N = N u / (1 - N u), gives
//   |S - s_ref| <= (K_p + 8) u (|U*_rc| delta_jk + sum_t sum_c |Y_t[r,c']| |W_t[c,c']|)   (1 - N u > 0.99)
// which is a worst-case bound, not a fudge factor; the absolute sums are computed here from the inputs.
#pragma once

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// PairDepth .. OutDepth: the m_axi depths of the top's bundles (>= each of their ports' sizes); every
// argument array here is exactly its bundle's depth long, as a co-simulation requires. The object holds
// the arrays (several MiB): make it static.
template <class T, int MaxCameras, int MaxObs, int MaxPairs, int MaxTerms, int MaxRowObs, int PairDepth, int TermDepth,
          int UDepth, int YDepth, int WDepth, int OutDepth>
struct SbaHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::STileWords<T> Wd;
  static_assert(PairDepth >= MaxPairs && TermDepth >= MaxTerms, "record bundle depths");
  static_assert(UDepth >= MaxCameras * Wd::kTile && YDepth >= MaxObs * Wd::kBlock, "U and Y bundle depths");
  static_assert(WDepth >= MaxObs * Wd::kBlock && OutDepth >= MaxPairs * Wd::kTile, "W and S bundle depths");

  explicit SbaHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int m = 0, num_pairs = 0, damping = 1;
  T mu = 0, lo = 0, hi = 0;
  lmhls::sba::STilePair pairs[PairDepth];
  lmhls::sba::STileTerm terms[TermDepth];
  Word u[UDepth], y[YDepth], w[WDepth], s[OutDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double md = 0, pd = 0, mud = 0, dd = 0, lod = 0, hid = 0;
    if (!in_.scalar("m", md) || !in_.scalar("num_pairs", pd) || !in_.scalar("mu", mud) || !in_.scalar("damping", dd) ||
        !in_.scalar("lo", lod) || !in_.scalar("hi", hid))
      return false;
    mu = static_cast<T>(mud);
    damping = static_cast<int>(dd);
    lo = static_cast<T>(lod);
    hi = static_cast<T>(hid);
    m = static_cast<int>(md);
    num_pairs = static_cast<int>(pd);
    if (m < 1 || m > MaxCameras || num_pairs < 1 || num_pairs > MaxPairs) {
      verdict.check(false, "golden sizes fit the top", fmt("m %g, pairs %g", md, pd));
      return false;
    }
    const std::vector<double>* pc = in_.get("pair_cam", 2L * num_pairs);
    const std::vector<double>* pp = in_.get("pair_ptr", num_pairs + 1L);
    const std::vector<double>* ty = in_.get("term_y");
    const std::vector<double>* tw = in_.get("term_w");
    const std::vector<double>* us = in_.get("u", 81L * m);
    const std::vector<double>* yv = in_.get("y");
    const std::vector<double>* wv = in_.get("w");
    s_ref_ = out_.get("s_ref", 81L * num_pairs);
    if (!pc || !pp || !ty || !tw || !us || !yv || !wv || !s_ref_) return false;
    const long terms_n = static_cast<long>(ty->size()), nobs = static_cast<long>(yv->size() / 27);
    if (static_cast<long>(tw->size()) != terms_n || terms_n > MaxTerms || (*pp)[num_pairs] != terms_n ||
        yv->size() != wv->size() || yv->size() % 27 != 0 || nobs > MaxObs) {
      verdict.check(false, "golden layout consistent and within the top's maxima",
                    fmt("%g terms, %g observations", static_cast<double>(terms_n), static_cast<double>(nobs)));
      return false;
    }
    for (long t = 0; t < terms_n; ++t) {
      if ((*ty)[t] < 0 || (*ty)[t] >= nobs || (*tw)[t] < 0 || (*tw)[t] >= nobs) {
        verdict.check(false, "golden term indices in range", "term " + std::to_string(t));
        return false;
      }
    }
    pair_cam_.assign(pc->begin(), pc->end());
    pair_ptr_.assign(pp->begin(), pp->end());
    term_y_.assign(ty->begin(), ty->end());
    term_w_.assign(tw->begin(), tw->end());
    u_flat_.assign(us->begin(), us->end());  // converted to T once: the values the top sees
    // U* for the bound, by the kernels' own damping (exact for the golden data, above).
    ustar_flat_ = u_flat_;
    for (int j = 0; j < m; ++j)
      for (int d = 0; d < 9; ++d) {
        T& x = ustar_flat_[81 * static_cast<std::size_t>(j) + 10 * d];
        x = lmhls::sba::damped_diagonal(x, mu, damping == 0 ? lmhls::sba::DampingMode::kAdditive : lmhls::sba::DampingMode::kDiagonal,
                                        lo, hi);
      }
    y_flat_.assign(yv->begin(), yv->end());
    w_flat_.assign(wv->begin(), wv->end());
    // Camera j's observation range (CCS): from the terms of its row, which include every observation of
    // camera j (each pairs with itself in the diagonal tile).
    std::vector<int> cam_ptr(static_cast<std::size_t>(m) + 1, 0);
    for (int j = 0; j < m; ++j) {
      int hi = cam_ptr[j];
      for (int p = 0; p < num_pairs; ++p)
        if (pair_cam_[2 * p] == j)
          for (int t = pair_ptr_[p]; t < pair_ptr_[p + 1]; ++t) hi = std::max(hi, term_y_[t] + 1);
      cam_ptr[j + 1] = hi;
    }
    const lmhls::sba::SbaStatus packed = lmhls::sba::pack_s_tile_layout<MaxPairs, MaxRowObs>(
        num_pairs, cam_ptr.data(), pair_cam_.data(), pair_ptr_.data(), term_y_.data(), term_w_.data(), pairs, terms);
    if (packed != lmhls::sba::SbaStatus::kOk) {
      verdict.check(false, "golden layout packs into pair and term records",
                    "status " + std::to_string(static_cast<int>(packed)));
      return false;
    }
    lmhls::sba::pack_blocks<T, 81, MaxCameras>(m, u_flat_.data(), u);
    lmhls::sba::pack_blocks<T, 27, MaxObs>(nobs, y_flat_.data(), y);
    lmhls::sba::pack_blocks<T, 27, MaxObs>(nobs, w_flat_.data(), w);
    // Sentinel: words past the listed tiles must stay untouched (pairs with no common point are never visited).
    fill_output_sentinel(s, OutDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    std::vector<T> tiles(81 * static_cast<std::size_t>(num_pairs));
    lmhls::sba::unpack_blocks<T, 81, MaxPairs>(num_pairs, s, tiles.data());
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    double worst_ratio = 0;
    int worst_pair = -1, bad = 0;
    for (int p = 0; p < num_pairs; ++p) {
      const int j = pair_cam_[2 * p], k = pair_cam_[2 * p + 1];
      const long K = pair_ptr_[p + 1] - pair_ptr_[p];
      for (int r = 0; r < 9; ++r) {
        for (int c = 0; c < 9; ++c) {
          double abs_sum = (j == k) ? std::fabs(static_cast<double>(ustar_flat_[81 * j + 9 * r + c])) : 0.0;
          for (int t = pair_ptr_[p]; t < pair_ptr_[p + 1]; ++t)
            for (int q = 0; q < 3; ++q)
              abs_sum += std::fabs(static_cast<double>(y_flat_[27L * term_y_[t] + 3 * r + q])) *
                         std::fabs(static_cast<double>(w_flat_[27L * term_w_[t] + 3 * c + q]));
          const double tol = (static_cast<double>(K) + 8.0) * unit * abs_sum;
          const double err = std::fabs(static_cast<double>(tiles[81 * p + 9 * r + c]) - (*s_ref_)[81L * p + 9 * r + c]);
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
    long padding = 0;
    for (int p = 0; p < num_pairs; ++p)
      for (int e = 81; e < Wd::kTile * Word::kLanes; ++e)
        if (!(s[Wd::kTile * p + e / Word::kLanes].v[e % Word::kLanes] == T(0))) ++padding;
    return finish_output_checks(verdict, padding, s, Wd::kTile * num_pairs, OutDepth, "the stored tiles", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* s_ref_ = nullptr;
  std::vector<int> pair_cam_, pair_ptr_, term_y_, term_w_;
  std::vector<T> u_flat_, ustar_flat_, y_flat_, w_flat_;
};

}  // namespace handoff
}  // namespace lmhls
