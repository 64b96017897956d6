// Vendor-style C-simulation testbench of the linearisation tops (hls/tops/sba_jacobian_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     m cameras, np points, cam_ptr and obs_point (CCS, sba_layout.hpp), the cameras (9 BAL
//                 parameters each), the points (3 each), the measured image points (2 per observation),
//                 the loss (RobustLoss as a number) and its scale; a camera that sees nothing, every value
//                 exact in float. The call is the whole problem, so the points need no renumbering.
//   expected.txt  rec_ref: each observation's record B, eps, A (26 scalars), weighted by sqrt(rho'), from
//                 forward-mode derivatives (Eigen's AutoDiffScalar) of a projection written apart from the
//                 kernel's (the point rotated by Rodrigues' formula, not through R), in long double;
//                 cost_ref: 1/2 sum rho(|eps|^2) of the same errors, in long double; abs_eps: each |eps|.
//
// Tolerance, per observation, u = unit roundoff of the top's scalar. Each entry is the end of a chain of at
// most about 20 roundings (the rotation's sine and cosine to about an ulp, R X + t, the division by the
// depth, the distortion polynomial, D, G J_l, the rows of A and B, the weight), and the golden inputs keep
// every intermediate within a small factor of its block's largest entry: depths 4 to 8 focal units,
// |p| <= 0.5, rotations of 0.1 to 1 rad, |k1|, |k2| <= 0.1. So an entry of a block (B, eps or A) is allowed
// 64 u times the largest reference entry of that block (a 3x margin over 20 u at a factor of 1); for eps
// the scale is the larger of |x| and |x^|, since eps = x - x^ may cancel. The cost: an error off by d changes
// 1/2 rho(|eps|^2) by at most |eps| d (rho' <= 1), so the cost may be off by the sum over observations of
// |eps| times eps's allowance, plus the double sum's own rounding (n + 8 units of 2^-53 of the cost).
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/jacobian_records.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// CountDepth .. JacDepth: the m_axi depths of the top's bundles; every argument array is exactly its
// bundle's depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxCameras, int MaxObs, int MaxPoints, int CountDepth, int ObsDepth, int CamDepth,
          int PointDepth, int MeasDepth, int JacDepth>
struct JacobianHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::JacobianWords<T> Wd;
  static_assert(CountDepth >= MaxCameras && ObsDepth >= MaxObs && CamDepth >= MaxCameras * Wd::kCamera,
                "count, observation and camera bundle depths");
  static_assert(PointDepth >= MaxPoints && MeasDepth >= MaxObs && JacDepth >= MaxObs * Wd::kRecord,
                "point, measurement and record bundle depths");

  explicit JacobianHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int m = 0, np = 0, loss = 0;
  T loss_scale = T(1);
  int counts[CountDepth], obs_point[ObsDepth];
  Word cameras[CamDepth], points[PointDepth], jac[JacDepth];
  double cost[1] = {0};
  lmhls::sba::ObservedPoint<T> measured[MeasDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double md = 0, nd = 0, ld = 0, sd = 0;
    if (!in_.scalar("m", md) || !in_.scalar("np", nd) || !in_.scalar("loss", ld) || !in_.scalar("loss_scale", sd))
      return false;
    m = static_cast<int>(md);
    np = static_cast<int>(nd);
    loss = static_cast<int>(ld);
    loss_scale = static_cast<T>(sd);
    if (m < 1 || m > MaxCameras || np < 1 || np > MaxPoints) {
      verdict.check(false, "golden sizes fit the top", fmt("m %g, np %g", md, nd));
      return false;
    }
    const std::vector<double>* cp = in_.get("cam_ptr", m + 1L);
    const std::vector<double>* op = in_.get("obs_point");
    const std::vector<double>* cams = in_.get("cameras", 9L * m);
    const std::vector<double>* pts = in_.get("points", 3L * np);
    const std::vector<double>* meas = in_.get("measured");
    if (!cp || !op || !cams || !pts || !meas) return false;
    const long nobs = static_cast<long>(op->size());
    ref_ = out_.get("rec_ref", 26 * nobs);
    abs_eps_ = out_.get("abs_eps", nobs);
    if (!ref_ || !abs_eps_ || !out_.scalar("cost_ref", cost_ref_)) return false;
    if (static_cast<long>(meas->size()) != 2 * nobs || nobs > MaxObs || (*cp)[0] != 0 || (*cp)[m] != nobs) {
      verdict.check(false, "golden layout consistent and within the top's maxima",
                    fmt("%g observations", static_cast<double>(nobs)));
      return false;
    }
    for (long o = 0; o < nobs; ++o)
      if ((*op)[o] < 0 || (*op)[o] >= np) {
        verdict.check(false, "golden point indices in range", "observation " + std::to_string(o));
        return false;
      }
    nobs_ = nobs;
    std::vector<T> cam_t(cams->begin(), cams->end()), pts_t(pts->begin(), pts->end());
    for (int j = 0; j < m; ++j) counts[j] = static_cast<int>((*cp)[j + 1] - (*cp)[j]);
    for (long o = 0; o < nobs; ++o) {
      obs_point[o] = static_cast<int>((*op)[o]);
      measured[o].v[0] = static_cast<T>((*meas)[2 * o]);
      measured[o].v[1] = static_cast<T>((*meas)[2 * o + 1]);
    }
    lmhls::sba::pack_blocks<T, 9, MaxCameras>(m, cam_t.data(), cameras);
    lmhls::sba::pack_blocks<T, 3, MaxPoints>(np, pts_t.data(), points);
    fill_output_sentinel(jac, JacDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    const int kB = lmhls::sba::kRecordB, kE = lmhls::sba::kRecordEps, kA = lmhls::sba::kRecordA;
    const int n = lmhls::sba::kRecordScalars;
    double worst_ratio = 0, cost_allowance = 0;
    long worst_obs = -1, bad = 0, padding = 0;
    for (long o = 0; o < nobs_; ++o) {
      T got[lmhls::sba::kRecordScalars];
      lmhls::unpack_words<T, lmhls::sba::kRecordScalars, Wd::kRecord>(jac + Wd::kRecord * o, got);
      const double* ref = ref_->data() + n * o;
      auto block_max = [&](int first, int count) {
        double s = 0;
        for (int k = first; k < first + count; ++k) s = std::fmax(s, std::fabs(ref[k]));
        return s;
      };
      const double scale_b = block_max(kB, lmhls::sba::kBBlock), scale_a = block_max(kA, lmhls::sba::kABlock);
      const double x_abs = std::fmax(std::fabs(static_cast<double>(measured[o].v[0])),
                                     std::fabs(static_cast<double>(measured[o].v[1])));
      const double scale_e = x_abs + block_max(kE, lmhls::sba::kMnp);
      cost_allowance += (*abs_eps_)[static_cast<std::size_t>(o)] * 64.0 * unit * scale_e;
      for (int k = 0; k < n; ++k) {
        const double scale = k < kE ? scale_b : k < kA ? scale_e : scale_a;
        const double tol = 64.0 * unit * scale;
        const double err = std::fabs(static_cast<double>(got[k]) - ref[k]);
        if (!(err <= tol)) ++bad;
        const double ratio = tol > 0 ? err / tol : (err > 0 ? 1e300 : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_obs = o;
        }
      }
      for (int r = n; r < Wd::kRecord * Word::kLanes; ++r)
        if (!(jac[Wd::kRecord * o + r / Word::kLanes].v[r % Word::kLanes] == T(0))) ++padding;
    }
    const double cost_tol = cost_allowance + (static_cast<double>(nobs_) + 8.0) * std::ldexp(cost_ref_, -53);
    verdict.check(std::fabs(cost[0] - cost_ref_) <= cost_tol, "the cost within its bound of the long-double reference",
                  fmt("%.17g", cost[0]) + " against " + fmt("%.17g", cost_ref_) + ", bound " + fmt("%.3g", cost_tol));
    verdict.check(bad == 0, "every record entry within the rounding bound of the long-double reference",
                  std::to_string(bad) + " entries outside; worst error/bound " + fmt("%.3g", worst_ratio) +
                      " at observation " + std::to_string(worst_obs));
    return finish_output_checks(verdict, padding, jac, static_cast<long>(Wd::kRecord) * nobs_, JacDepth, "records",
                                heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* ref_ = nullptr;
  const std::vector<double>* abs_eps_ = nullptr;
  double cost_ref_ = 0;
  long nobs_ = 0;
};

}  // namespace handoff
}  // namespace lmhls
