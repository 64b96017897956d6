// Vendor-style C-simulation testbench of the camera-blocks tops (hls/tops/sba_camblocks_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     m cameras, cam_ptr (CCS, sba_layout.hpp), A (18 per observation), B (6), eps (2); a camera
//                 that sees nothing, one with many observations, all values exact in float.
//   expected.txt  u_ref (81 per camera), w_ref (27 per observation), pt_ref (9 per observation: the upper
//                 triangle of B^T B, then B^T eps), eps_a_ref (9 per camera), from sums in long double
//                 (exact for these inputs but for the last rounding to double).
//
// Tolerance, u = unit roundoff of the top's scalar. An entry of U_j (or eps_a_j) of camera j with K_j
// observations sums K_j terms, each two products and an add (3 roundings), into one of L lanes (at most
// K_j adds), and the lanes fold in ceil(log2 L) <= 3 levels, so by the bound for a sum in any order
// |U - U_ref| <= gamma_(K_j + 6) sum_o (|a_r a_c| + |a'_r a'_c|) (a, a' the rows of A_o); the check allows
// (K_j + 7) u times that absolute sum, computed from the inputs. An entry of W_ij is two products and an
// add: 3 u (|a_r b_c| + |a'_r b'_c|), and so is a point term.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// CountDepth .. EpsADepth: the m_axi depths of the top's bundles; every argument array is exactly its
// bundle's depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxCameras, int MaxObs, int CountDepth, int JacDepth, int WDepth, int PtDepth, int UDepth,
          int EpsADepth>
struct CameraBlocksHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::CameraBlocksWords<T> Wd;
  static_assert(CountDepth >= MaxCameras && JacDepth >= MaxObs * Wd::kRecord && WDepth >= MaxObs * Wd::kBlock,
                "count, record and W bundle depths");
  static_assert(PtDepth >= MaxObs * Wd::kPointTerm && UDepth >= MaxCameras * Wd::kTile &&
                    EpsADepth >= MaxCameras * Wd::kCamera,
                "point-term, U and eps_a bundle depths");

  explicit CameraBlocksHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int m = 0;
  int counts[CountDepth];
  Word jac[JacDepth], w[WDepth], pt[PtDepth], u[UDepth], eps_a[EpsADepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double md = 0;
    if (!in_.scalar("m", md)) return false;
    m = static_cast<int>(md);
    if (m < 1 || m > MaxCameras) {
      verdict.check(false, "golden sizes fit the top", fmt("m %g", md));
      return false;
    }
    const std::vector<double>* cp = in_.get("cam_ptr", m + 1L);
    const std::vector<double>* av = in_.get("a");
    const std::vector<double>* bv = in_.get("b");
    const std::vector<double>* ev = in_.get("eps");
    if (!cp || !av || !bv || !ev) return false;
    nobs_ = static_cast<long>(ev->size()) / 2;
    if (static_cast<long>(av->size()) != 18 * nobs_ || static_cast<long>(bv->size()) != 6 * nobs_ ||
        static_cast<long>(ev->size()) != 2 * nobs_ || nobs_ > MaxObs || (*cp)[0] != 0 || (*cp)[m] != nobs_) {
      verdict.check(false, "golden layout consistent and within the top's maxima",
                    fmt("%g observations", static_cast<double>(nobs_)));
      return false;
    }
    u_ref_ = out_.get("u_ref", 81L * m);
    w_ref_ = out_.get("w_ref", 27L * nobs_);
    ea_ref_ = out_.get("eps_a_ref", 9L * m);
    pt_ref_ = out_.get("pt_ref", 9L * nobs_);
    if (!u_ref_ || !w_ref_ || !ea_ref_ || !pt_ref_) return false;
    cam_ptr_.assign(cp->begin(), cp->end());
    a_.assign(av->begin(), av->end());  // converted to T once: the values the top sees
    b_.assign(bv->begin(), bv->end());
    eps_.assign(ev->begin(), ev->end());
    for (int j = 0; j < m; ++j) counts[j] = cam_ptr_[j + 1] - cam_ptr_[j];
    lmhls::sba::pack_jacobian_records<T>(0, nobs_, a_.data(), b_.data(), eps_.data(), jac);
    fill_output_sentinel(w, WDepth);
    fill_output_sentinel(pt, PtDepth);
    fill_output_sentinel(u, UDepth);
    fill_output_sentinel(eps_a, EpsADepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    std::vector<T> gu(81 * static_cast<std::size_t>(m)), gw(27 * static_cast<std::size_t>(nobs_)),
        ge(9 * static_cast<std::size_t>(m));
    lmhls::sba::unpack_blocks<T, 81, MaxCameras>(m, u, gu.data());
    lmhls::sba::unpack_blocks<T, 27, MaxObs>(nobs_, w, gw.data());
    lmhls::sba::unpack_blocks<T, 9, MaxCameras>(m, eps_a, ge.data());
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    auto A = [&](long o, int k) { return std::fabs(static_cast<double>(a_[18 * o + k])); };
    int bad_u = 0, bad_e = 0, bad_w = 0;
    for (int j = 0; j < m; ++j) {
      const int K = cam_ptr_[j + 1] - cam_ptr_[j];
      for (int r = 0; r < 9; ++r) {
        for (int c = 0; c < 9; ++c) {
          double abs_sum = 0;
          for (int o = cam_ptr_[j]; o < cam_ptr_[j + 1]; ++o) abs_sum += A(o, r) * A(o, c) + A(o, 9 + r) * A(o, 9 + c);
          const double err = std::fabs(static_cast<double>(gu[81 * j + 9 * r + c]) - (*u_ref_)[81L * j + 9 * r + c]);
          if (!(err <= (K + 7.0) * unit * abs_sum)) ++bad_u;
        }
        double abs_sum = 0;
        for (int o = cam_ptr_[j]; o < cam_ptr_[j + 1]; ++o)
          abs_sum += A(o, r) * std::fabs(static_cast<double>(eps_[2 * o])) +
                     A(o, 9 + r) * std::fabs(static_cast<double>(eps_[2 * o + 1]));
        const double err = std::fabs(static_cast<double>(ge[9 * j + r]) - (*ea_ref_)[9L * j + r]);
        if (!(err <= (K + 7.0) * unit * abs_sum)) ++bad_e;
      }
    }
    for (long o = 0; o < nobs_; ++o)
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 3; ++c) {
          const double bound = 3 * unit *
                               (A(o, r) * std::fabs(static_cast<double>(b_[6 * o + c])) +
                                A(o, 9 + r) * std::fabs(static_cast<double>(b_[6 * o + 3 + c])));
          if (!(std::fabs(static_cast<double>(gw[27 * o + 3 * r + c]) - (*w_ref_)[27 * o + 3 * r + c]) <= bound)) ++bad_w;
        }
    // The point terms: V's 6 and eps_b's 3 of each observation, two products and an add each: 3 u times
    // the absolute terms, as for W.
    std::vector<T> gp(9 * static_cast<std::size_t>(nobs_));
    lmhls::sba::unpack_blocks<T, 9, MaxObs>(nobs_, pt, gp.data());
    auto Bv = [&](long o, int k) { return std::fabs(static_cast<double>(b_[6 * o + k])); };
    int bad_p = 0;
    for (long o = 0; o < nobs_; ++o) {
      int e = 0;
      for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c, ++e)
          if (!(std::fabs(static_cast<double>(gp[9 * o + e]) - (*pt_ref_)[9 * o + e]) <=
                3 * unit * (Bv(o, r) * Bv(o, c) + Bv(o, 3 + r) * Bv(o, 3 + c))))
            ++bad_p;
      for (int r = 0; r < 3; ++r, ++e)
        if (!(std::fabs(static_cast<double>(gp[9 * o + e]) - (*pt_ref_)[9 * o + e]) <=
              3 * unit * (Bv(o, r) * std::fabs(static_cast<double>(eps_[2 * o])) +
                          Bv(o, 3 + r) * std::fabs(static_cast<double>(eps_[2 * o + 1])))))
          ++bad_p;
    }
    verdict.check(bad_p == 0, "every point term within the rounding bound of the long-double reference",
                  std::to_string(bad_p) + " entries outside");
    verdict.check(bad_u == 0, "every U entry within the rounding bound of the long-double reference",
                  std::to_string(bad_u) + " entries outside");
    verdict.check(bad_e == 0, "every eps_a entry within the rounding bound of the long-double reference",
                  std::to_string(bad_e) + " entries outside");
    verdict.check(bad_w == 0, "every W entry within the rounding bound of the long-double reference",
                  std::to_string(bad_w) + " entries outside");
    long pad_u = 0, pad_e = 0, pad_w = 0, pad_p = 0;
    for (int j = 0; j < m; ++j) {
      for (int k = 81; k < Wd::kTile * Word::kLanes; ++k)
        if (!(u[Wd::kTile * j + k / Word::kLanes].v[k % Word::kLanes] == T(0))) ++pad_u;
      for (int k = 9; k < Wd::kCamera * Word::kLanes; ++k)
        if (!(eps_a[Wd::kCamera * j + k / Word::kLanes].v[k % Word::kLanes] == T(0))) ++pad_e;
    }
    for (long o = 0; o < nobs_; ++o)
      for (int k = 27; k < Wd::kBlock * Word::kLanes; ++k)
        if (!(w[Wd::kBlock * o + k / Word::kLanes].v[k % Word::kLanes] == T(0))) ++pad_w;
    for (long o = 0; o < nobs_; ++o)
      for (int k = 9; k < Wd::kPointTerm * Word::kLanes; ++k)
        if (!(pt[Wd::kPointTerm * o + k / Word::kLanes].v[k % Word::kLanes] == T(0))) ++pad_p;
    check_output_words(verdict, pad_w, w, static_cast<long>(Wd::kBlock) * nobs_, WDepth, "W");
    check_output_words(verdict, pad_p, pt, static_cast<long>(Wd::kPointTerm) * nobs_, PtDepth, "the point terms");
    check_output_words(verdict, pad_u, u, static_cast<long>(Wd::kTile) * m, UDepth, "U");
    return finish_output_checks(verdict, pad_e, eps_a, static_cast<long>(Wd::kCamera) * m, EpsADepth, "eps_a", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* u_ref_ = nullptr;
  const std::vector<double>* w_ref_ = nullptr;
  const std::vector<double>* ea_ref_ = nullptr;
  const std::vector<double>* pt_ref_ = nullptr;
  long nobs_ = 0;
  std::vector<int> cam_ptr_;
  std::vector<T> a_, b_, eps_;
};

}  // namespace handoff
}  // namespace lmhls
