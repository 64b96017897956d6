// Vendor-style C-simulation testbench of the Y-block tops (hls/tops/sba_yblocks_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     np points, obs_point (the point of each observation), W (27 per observation), V*^-1 (9
//                 per point); all values exact in float. The call is the whole problem.
//   expected.txt  y_ref: Y_o = W_o V*^-1_i in long double (exact for these inputs but for the last rounding
//                 to double).
//
// Tolerance, per entry (r, c), u = unit roundoff of the top's scalar: a 3-term dot of products rounds each
// product once and adds twice, so |Y - y_ref| <= gamma_3 sum_q |W[r,q]| |V[q,c]|; the check allows 4 u times
// that absolute sum (gamma_3 < 3.0001 u), computed from the inputs.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/y_blocks.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// ObsDepth .. OutDepth: the m_axi depths of the top's bundles; every argument array is exactly its bundle's
// depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxObs, int MaxPoints, int ObsDepth, int WDepth, int VinvDepth, int OutDepth>
struct YBlocksHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::YWords<T> Wd;
  static_assert(ObsDepth >= MaxObs && WDepth >= MaxObs * Wd::kBlock && VinvDepth >= MaxPoints * Wd::kVinv &&
                    OutDepth >= MaxObs * Wd::kBlock,
                "bundle depths");

  explicit YBlocksHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int n = 0, np = 0;
  int obs_point[ObsDepth];
  Word w[WDepth], vinv[VinvDepth], y[OutDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double nd = 0;
    if (!in_.scalar("np", nd)) return false;
    np = static_cast<int>(nd);
    const std::vector<double>* op = in_.get("obs_point");
    if (!op) return false;
    n = static_cast<int>(op->size());
    if (np < 1 || np > MaxPoints || n < 1 || n > MaxObs) {
      verdict.check(false, "golden sizes fit the top", fmt("np %g, %g observations", nd, static_cast<double>(n)));
      return false;
    }
    const std::vector<double>* wv = in_.get("w", 27L * n);
    const std::vector<double>* vi = in_.get("vinv", 9L * np);
    ref_ = out_.get("y_ref", 27L * n);
    if (!wv || !vi || !ref_) return false;
    for (int o = 0; o < n; ++o)
      if ((*op)[o] < 0 || (*op)[o] >= np) {
        verdict.check(false, "golden point indices in range", "observation " + std::to_string(o));
        return false;
      }
    obs_point_.assign(op->begin(), op->end());
    w_flat_.assign(wv->begin(), wv->end());  // converted to T once: the values the top sees
    vinv_.assign(vi->begin(), vi->end());
    for (int o = 0; o < n; ++o) obs_point[o] = obs_point_[o];
    lmhls::sba::pack_blocks<T, 27, MaxObs>(n, w_flat_.data(), w);
    lmhls::sba::pack_blocks<T, 9, MaxPoints>(np, vinv_.data(), vinv);
    fill_output_sentinel(y, OutDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    std::vector<T> got(27 * static_cast<std::size_t>(n));
    lmhls::sba::unpack_blocks<T, 27, MaxObs>(n, y, got.data());
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    double worst_ratio = 0;
    int worst_obs = -1, bad = 0;
    for (int o = 0; o < n; ++o)
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 3; ++c) {
          double abs_sum = 0;
          for (int q = 0; q < 3; ++q)
            abs_sum += std::fabs(static_cast<double>(w_flat_[27L * o + 3 * r + q])) *
                       std::fabs(static_cast<double>(vinv_[9L * obs_point_[o] + 3 * q + c]));
          const double tol = 4.0 * unit * abs_sum;
          const double err = std::fabs(static_cast<double>(got[27L * o + 3 * r + c]) - (*ref_)[27L * o + 3 * r + c]);
          if (!(err <= tol)) ++bad;
          const double ratio = tol > 0 ? err / tol : (err > 0 ? 1e300 : 0.0);
          if (ratio > worst_ratio) {
            worst_ratio = ratio;
            worst_obs = o;
          }
        }
    verdict.check(bad == 0, "every Y entry within the rounding bound of the long-double reference",
                  std::to_string(bad) + " entries outside; worst error/bound " + fmt("%.3g", worst_ratio) +
                      " at observation " + std::to_string(worst_obs));
    long padding = 0;
    for (int o = 0; o < n; ++o)
      for (int e = 27; e < Wd::kBlock * Word::kLanes; ++e)
        if (!(y[Wd::kBlock * o + e / Word::kLanes].v[e % Word::kLanes] == T(0))) ++padding;
    return finish_output_checks(verdict, padding, y, static_cast<long>(Wd::kBlock) * n, OutDepth, "Y", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* ref_ = nullptr;
  std::vector<int> obs_point_;
  std::vector<T> w_flat_, vinv_;
};

}  // namespace handoff
}  // namespace lmhls
