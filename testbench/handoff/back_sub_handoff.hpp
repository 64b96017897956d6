// Vendor-style C-simulation testbench of the back-substitution tops (hls/tops/sba_backsub_*.cpp).
//
// As for the S-tile tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     m cameras, n points, the flat point layout of hls/sba/sba_layout.hpp (point_ptr,
//                 point_obs, obs_camera), W (27 per observation), V*^-1 (9 per point), eps_b (3 per point),
//                 delta_a (9 per camera); lists of 1 .. m observations, all values exact in float.
//   expected.txt  delta_b_ref: delta_b_i = V*^-1_i (eps_b_i - sum_j W_ij^T delta_a_j) from sums in long
//                 double (exact for these inputs but for the last rounding to double).
//
// Tolerance, per entry r of point i with K_i terms, u = unit roundoff of the top's scalar. Each term's
// column sum is a chain of 9 products and adds, the terms add into one lane (K_i adds), eps_b minus it is one
// rounding: |rhs_c - rhs_ref_c| <= gamma_(K_i + 10) A_c with A_c = |eps_b_c| + sum_t sum_q |W_t[q,c]| |da_t[q]|.
// The 3-term product V*^-1 rhs adds gamma_3 sum_c |V_rc| |rhs_c| <= gamma_3 sum_c |V_rc| A_c, so
//   |delta_b_r - ref_r| <= (K_i + 13) u sum_c |V_rc| A_c / (1 - (K_i + 13) u)
// and the check allows 1.01 x (K_i + 13) u sum_c |V_rc| A_c: a worst-case bound computed from the inputs.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// CountDepth .. OutDepth: the m_axi depths of the top's bundles; every argument array is exactly its
// bundle's depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxPoints, int MaxTerms, int MaxObs, int MaxCameras, int CountDepth, int PointDepth,
          int TermDepth, int WDepth, int DeltaADepth, int OutDepth>
struct BackSubHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::BackSubWords<T> Wd;
  static_assert(CountDepth >= MaxPoints && PointDepth >= MaxPoints * Wd::kPoint && TermDepth >= MaxTerms,
                "count, point and term bundle depths");
  static_assert(WDepth >= MaxObs * Wd::kBlock && DeltaADepth >= MaxCameras * Wd::kCamera && OutDepth >= MaxPoints,
                "W, delta_a and delta_b bundle depths");

  explicit BackSubHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int n = 0, m = 0;
  int counts[CountDepth];
  lmhls::sba::BackSubTerm terms[TermDepth];
  Word point_words[PointDepth], w[WDepth], delta_a[DeltaADepth], delta_b[OutDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double md = 0, nd = 0;
    if (!in_.scalar("m", md) || !in_.scalar("n", nd)) return false;
    m = static_cast<int>(md);
    n = static_cast<int>(nd);
    if (m < 1 || m > MaxCameras || n < 1 || n > MaxPoints) {
      verdict.check(false, "golden sizes fit the top", fmt("m %g, n %g", md, nd));
      return false;
    }
    const std::vector<double>* pp = in_.get("point_ptr", n + 1L);
    const std::vector<double>* po = in_.get("point_obs");
    const std::vector<double>* oc = in_.get("obs_camera");
    const std::vector<double>* wv = in_.get("w");
    const std::vector<double>* vi = in_.get("vinv", 9L * n);
    const std::vector<double>* eb = in_.get("eps_b", 3L * n);
    const std::vector<double>* da = in_.get("delta_a", 9L * m);
    ref_ = out_.get("delta_b_ref", 3L * n);
    if (!pp || !po || !oc || !wv || !vi || !eb || !da || !ref_) return false;
    const long nobs = static_cast<long>(oc->size());
    if (static_cast<long>(po->size()) != nobs || static_cast<long>(wv->size()) != 27 * nobs || nobs > MaxObs ||
        nobs > MaxTerms || (*pp)[0] != 0 || (*pp)[n] != nobs) {
      verdict.check(false, "golden layout consistent and within the top's maxima",
                    fmt("%g observations", static_cast<double>(nobs)));
      return false;
    }
    for (long o = 0; o < nobs; ++o) {
      if ((*po)[o] < 0 || (*po)[o] >= nobs || (*oc)[o] < 0 || (*oc)[o] >= m) {
        verdict.check(false, "golden indices in range", "entry " + std::to_string(o));
        return false;
      }
    }
    point_ptr_.assign(pp->begin(), pp->end());
    point_obs_.assign(po->begin(), po->end());
    obs_camera_.assign(oc->begin(), oc->end());
    w_flat_.assign(wv->begin(), wv->end());  // converted to T once: the values the top sees
    vinv_.assign(vi->begin(), vi->end());
    eps_b_.assign(eb->begin(), eb->end());
    da_flat_.assign(da->begin(), da->end());
    lmhls::sba::pack_back_sub_terms(0, n, lmhls::sba::back_sub_lanes<T, lmhls::Kintex7Fpu200<T>>(), point_ptr_.data(),
                                    point_obs_.data(), obs_camera_.data(), counts, terms);
    std::vector<T> pin(12 * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      for (int e = 0; e < 12; ++e) pin[12 * i + e] = e < 9 ? vinv_[9 * i + e] : eps_b_[3 * i + e - 9];
    lmhls::sba::pack_blocks<T, 12, MaxPoints>(n, pin.data(), point_words);
    lmhls::sba::pack_blocks<T, 27, MaxObs>(nobs, w_flat_.data(), w);
    lmhls::sba::pack_blocks<T, 9, MaxCameras>(m, da_flat_.data(), delta_a);
    // Sentinel: words past the n points must stay untouched.
    fill_output_sentinel(delta_b, OutDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    double worst_ratio = 0;
    int worst_point = -1, bad = 0;
    for (int i = 0; i < n; ++i) {
      const int K = point_ptr_[i + 1] - point_ptr_[i];
      double a[3];
      for (int c = 0; c < 3; ++c) {
        a[c] = std::fabs(static_cast<double>(eps_b_[3 * i + c]));
        for (int k = point_ptr_[i]; k < point_ptr_[i + 1]; ++k) {
          const int o = point_obs_[k], j = obs_camera_[o];
          for (int q = 0; q < 9; ++q)
            a[c] += std::fabs(static_cast<double>(w_flat_[27L * o + 3 * q + c])) *
                    std::fabs(static_cast<double>(da_flat_[9L * j + q]));
        }
      }
      for (int r = 0; r < 3; ++r) {
        double bound = 0;
        for (int c = 0; c < 3; ++c) bound += std::fabs(static_cast<double>(vinv_[9 * i + 3 * r + c])) * a[c];
        const double tol = 1.01 * (K + 13.0) * unit * bound;
        const double err = std::fabs(static_cast<double>(delta_b[i].v[r]) - (*ref_)[3L * i + r]);
        if (!(err <= tol)) ++bad;
        const double ratio = tol > 0 ? err / tol : (err > 0 ? 1e300 : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_point = i;
        }
      }
    }
    verdict.check(bad == 0, "every delta_b entry within the rounding bound of the long-double reference",
                  std::to_string(bad) + " entries outside; worst error/bound " + fmt("%.3g", worst_ratio) +
                      " at point " + std::to_string(worst_point));
    long padding = 0;
    for (int i = 0; i < n; ++i)
      for (int l = 3; l < Word::kLanes; ++l)
        if (!(delta_b[i].v[l] == T(0))) ++padding;
    return finish_output_checks(verdict, padding, delta_b, n, OutDepth, "delta_b", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* ref_ = nullptr;
  std::vector<int> point_ptr_, point_obs_, obs_camera_;
  std::vector<T> w_flat_, vinv_, eps_b_, da_flat_;
};

}  // namespace handoff
}  // namespace lmhls
