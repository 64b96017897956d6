// Vendor-style C-simulation testbench of the reduced right-hand-side tops (hls/tops/sba_erhs_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     m cameras, np points, cam_ptr and obs_point (CCS, sba_layout.hpp), Y (27 per
//                 observation), eps_a (9 per camera), eps_b (3 per point); a camera that sees nothing, all
//                 values exact in float. The call is the whole problem, so the points need no renumbering.
//   expected.txt  e_ref: e_j = eps_a_j - sum_i Y_ij eps_b_i from sums in long double (exact for these
//                 inputs but for the last rounding to double).
//
// Tolerance, per entry r of camera j with K_j observations, u = unit roundoff of the top's scalar: each
// term is a 3-product dot (3 roundings), it adds into one of L lanes (at most K_j adds), the lanes fold in
// ceil(log2 L) <= 3 levels and the sum is subtracted from eps_a (1), so by the bound for a sum in any
// order, |e - e_ref| <= gamma_(K_j + 7) (|eps_a_r| + sum_o sum_q |Y_o[r,q]| |eps_b_o[q]|); the check allows
// (K_j + 8) u times that absolute sum, computed from the inputs.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// CountDepth .. OutDepth: the m_axi depths of the top's bundles; every argument array is exactly its
// bundle's depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxCameras, int MaxObs, int MaxPoints, int CountDepth, int ObsDepth, int YDepth, int EpsBDepth,
          int EpsADepth, int OutDepth>
struct ERhsHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::ERhsWords<T> Wd;
  static_assert(CountDepth >= MaxCameras && ObsDepth >= MaxObs && YDepth >= MaxObs * Wd::kBlock,
                "count, observation and Y bundle depths");
  static_assert(EpsBDepth >= MaxPoints && EpsADepth >= MaxCameras * Wd::kCamera && OutDepth >= MaxCameras * Wd::kCamera,
                "eps_b, eps_a and e bundle depths");

  explicit ERhsHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int m = 0, np = 0;
  int counts[CountDepth], obs_point[ObsDepth];
  Word y[YDepth], eps_b[EpsBDepth], eps_a[EpsADepth], e[OutDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double md = 0, nd = 0;
    if (!in_.scalar("m", md) || !in_.scalar("np", nd)) return false;
    m = static_cast<int>(md);
    np = static_cast<int>(nd);
    if (m < 1 || m > MaxCameras || np < 1 || np > MaxPoints) {
      verdict.check(false, "golden sizes fit the top", fmt("m %g, np %g", md, nd));
      return false;
    }
    const std::vector<double>* cp = in_.get("cam_ptr", m + 1L);
    const std::vector<double>* op = in_.get("obs_point");
    const std::vector<double>* yv = in_.get("y");
    const std::vector<double>* ea = in_.get("eps_a", 9L * m);
    const std::vector<double>* eb = in_.get("eps_b", 3L * np);
    ref_ = out_.get("e_ref", 9L * m);
    if (!cp || !op || !yv || !ea || !eb || !ref_) return false;
    const long nobs = static_cast<long>(op->size());
    if (static_cast<long>(yv->size()) != 27 * nobs || nobs > MaxObs || (*cp)[0] != 0 || (*cp)[m] != nobs) {
      verdict.check(false, "golden layout consistent and within the top's maxima",
                    fmt("%g observations", static_cast<double>(nobs)));
      return false;
    }
    for (long o = 0; o < nobs; ++o)
      if ((*op)[o] < 0 || (*op)[o] >= np) {
        verdict.check(false, "golden point indices in range", "observation " + std::to_string(o));
        return false;
      }
    cam_ptr_.assign(cp->begin(), cp->end());
    obs_point_.assign(op->begin(), op->end());
    y_flat_.assign(yv->begin(), yv->end());  // converted to T once: the values the top sees
    eps_a_.assign(ea->begin(), ea->end());
    eps_b_.assign(eb->begin(), eb->end());
    for (int j = 0; j < m; ++j) counts[j] = cam_ptr_[j + 1] - cam_ptr_[j];
    for (long o = 0; o < nobs; ++o) obs_point[o] = obs_point_[o];
    lmhls::sba::pack_blocks<T, 27, MaxObs>(nobs, y_flat_.data(), y);
    lmhls::sba::pack_blocks<T, 3, MaxPoints>(np, eps_b_.data(), eps_b);
    lmhls::sba::pack_blocks<T, 9, MaxCameras>(m, eps_a_.data(), eps_a);
    fill_output_sentinel(e, OutDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    std::vector<T> got(9 * static_cast<std::size_t>(m));
    lmhls::sba::unpack_blocks<T, 9, MaxCameras>(m, e, got.data());
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    double worst_ratio = 0;
    int worst_camera = -1, bad = 0;
    for (int j = 0; j < m; ++j) {
      const int K = cam_ptr_[j + 1] - cam_ptr_[j];
      for (int r = 0; r < 9; ++r) {
        double abs_sum = std::fabs(static_cast<double>(eps_a_[9 * j + r]));
        for (int o = cam_ptr_[j]; o < cam_ptr_[j + 1]; ++o)
          for (int q = 0; q < 3; ++q)
            abs_sum += std::fabs(static_cast<double>(y_flat_[27L * o + 3 * r + q])) *
                       std::fabs(static_cast<double>(eps_b_[3 * obs_point_[o] + q]));
        const double tol = (K + 8.0) * unit * abs_sum;
        const double err = std::fabs(static_cast<double>(got[9 * j + r]) - (*ref_)[9L * j + r]);
        if (!(err <= tol)) ++bad;
        const double ratio = tol > 0 ? err / tol : (err > 0 ? 1e300 : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_camera = j;
        }
      }
    }
    verdict.check(bad == 0, "every e entry within the rounding bound of the long-double reference",
                  std::to_string(bad) + " entries outside; worst error/bound " + fmt("%.3g", worst_ratio) +
                      " at camera " + std::to_string(worst_camera));
    long padding = 0;
    for (int j = 0; j < m; ++j)
      for (int r = 9; r < Wd::kCamera * Word::kLanes; ++r)
        if (!(e[Wd::kCamera * j + r / Word::kLanes].v[r % Word::kLanes] == T(0))) ++padding;
    return finish_output_checks(verdict, padding, e, static_cast<long>(Wd::kCamera) * m, OutDepth, "e", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* ref_ = nullptr;
  std::vector<int> cam_ptr_, obs_point_;
  std::vector<T> y_flat_, eps_a_, eps_b_;
};

}  // namespace handoff
}  // namespace lmhls
