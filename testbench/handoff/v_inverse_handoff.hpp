// Vendor-style C-simulation testbench of the point-inverse tops (hls/tops/sba_vinv_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     n points, the damping (mu, damping, lo, hi) and V (9 per point, undamped): A A^T + D with
//                 small dyadic entries, positive semidefinite; V* = V damped is positive definite and, like
//                 V, exact in float.
//   expected.txt  vinv_ref: the inverses of V* by Gauss-Jordan with partial pivoting in long double (another
//                 algorithm than the kernel's adjugate), rounded to double.
//
// Tolerance, per entry, u = unit roundoff of the top's scalar, to first order in u: the kernel forms entry
// k of the adjugate as a difference of two products, C_k = p - q, with |fl(C_k) - C_k| <= gamma_2 (|p| +
// |q|) = e_k; the determinant from the first row's cofactors, with error e_det <= gamma_3 sum_j |v_0j|
// |C_0j| + sum_j |v_0j| e_0j; the inverse entry C_k / det through a reciprocal and a product (2 roundings).
// So |inv_k - ref_k| <= e_k / |det| + |C_k| e_det / det^2 + 2 u |inv_k|, plus the reference's own
// rounding (|ref_k| 2^-53); the check allows 1.1 times that sum (the factor covers the second-order terms,
// which are below 1 % for these condition numbers), computed from the inputs.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/v_inverse.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// InDepth, OutDepth: the m_axi depths of the top's bundles; every argument array is exactly its bundle's
// depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxPoints, int InDepth, int OutDepth>
struct VInverseHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::VInverseWords<T> Wd;
  static_assert(InDepth >= MaxPoints * Wd::kBlock && OutDepth >= MaxPoints * Wd::kBlock, "bundle depths");

  explicit VInverseHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int n = 0, damping = 1;
  T mu = 0, lo = 0, hi = 0;
  Word v[InDepth], vinv[OutDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double nd = 0, mud = 0, dd = 0, lod = 0, hid = 0;
    if (!in_.scalar("n", nd) || !in_.scalar("mu", mud) || !in_.scalar("damping", dd) || !in_.scalar("lo", lod) ||
        !in_.scalar("hi", hid))
      return false;
    mu = static_cast<T>(mud);
    damping = static_cast<int>(dd);
    lo = static_cast<T>(lod);
    hi = static_cast<T>(hid);
    n = static_cast<int>(nd);
    if (n < 1 || n > MaxPoints) {
      verdict.check(false, "golden size fits the top", fmt("n %g", nd));
      return false;
    }
    const std::vector<double>* vs = in_.get("v", 9L * n);
    ref_ = out_.get("vinv_ref", 9L * n);
    if (!vs || !ref_) return false;
    v_.assign(vs->begin(), vs->end());  // converted to T once: the values the top sees
    lmhls::sba::pack_blocks<T, 9, MaxPoints>(n, v_.data(), v);
    // From here v_ is V*, for the bound: damped by the kernels' own function (exact for the golden data).
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        T& x = v_[9 * static_cast<std::size_t>(i) + 4 * d];
        x = lmhls::sba::damped_diagonal(x, mu, damping == 0 ? lmhls::sba::DampingMode::kAdditive : lmhls::sba::DampingMode::kDiagonal,
                                        lo, hi);
      }
    fill_output_sentinel(vinv, OutDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    std::vector<T> got(9 * static_cast<std::size_t>(n));
    lmhls::sba::unpack_blocks<T, 9, MaxPoints>(n, vinv, got.data());
    const double u = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    // Entry k of the adjugate is v[a] v[b] - v[c] v[d] (hls/sba/v_inverse.hpp, invert_spd3).
    static const int prod[9][4] = {{4, 8, 5, 7}, {2, 7, 1, 8}, {1, 5, 2, 4}, {5, 6, 3, 8}, {0, 8, 2, 6},
                                   {2, 3, 0, 5}, {3, 7, 4, 6}, {1, 6, 0, 7}, {0, 4, 1, 3}};
    double worst_ratio = 0;
    int worst_point = -1, bad = 0;
    for (int i = 0; i < n; ++i) {
      double vs[9];
      for (int e = 0; e < 9; ++e) vs[e] = static_cast<double>(v_[9 * i + e]);
      double C[9], eC[9];
      for (int k = 0; k < 9; ++k) {
        const double p = vs[prod[k][0]] * vs[prod[k][1]], q = vs[prod[k][2]] * vs[prod[k][3]];
        C[k] = p - q;
        eC[k] = 2.0001 * u * (std::fabs(p) + std::fabs(q));
      }
      const double det = vs[0] * C[0] + vs[1] * C[3] + vs[2] * C[6];
      const double edet = 3.0001 * u * (std::fabs(vs[0] * C[0]) + std::fabs(vs[1] * C[3]) + std::fabs(vs[2] * C[6])) +
                          std::fabs(vs[0]) * eC[0] + std::fabs(vs[1]) * eC[3] + std::fabs(vs[2]) * eC[6];
      for (int k = 0; k < 9; ++k) {
        const double inv = C[k] / det;
        const double tol = 1.1 * (eC[k] / std::fabs(det) + std::fabs(C[k]) * edet / (det * det) + 2.0 * u * std::fabs(inv) +
                                  std::ldexp(std::fabs((*ref_)[9L * i + k]), -53));
        const double err = std::fabs(static_cast<double>(got[9 * i + k]) - (*ref_)[9L * i + k]);
        if (!(err <= tol)) ++bad;
        const double ratio = tol > 0 ? err / tol : (err > 0 ? 1e300 : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_point = i;
        }
      }
    }
    verdict.check(bad == 0, "every V*^-1 entry within the rounding bound of the long-double reference",
                  std::to_string(bad) + " entries outside; worst error/bound " + fmt("%.3g", worst_ratio) +
                      " at point " + std::to_string(worst_point));
    long padding = 0;
    for (int i = 0; i < n; ++i)
      for (int e = 9; e < Wd::kBlock * Word::kLanes; ++e)
        if (!(vinv[Wd::kBlock * i + e / Word::kLanes].v[e % Word::kLanes] == T(0))) ++padding;
    return finish_output_checks(verdict, padding, vinv, static_cast<long>(Wd::kBlock) * n, OutDepth, "V*^-1", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* ref_ = nullptr;
  std::vector<T> v_;
};

}  // namespace handoff
}  // namespace lmhls
