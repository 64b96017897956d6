// Vendor-style C-simulation testbench of the point-blocks tops (hls/tops/sba_ptblocks_*.cpp).
//
// As for the other SBA tops (sba_handoff.hpp), each tb_<top>.cpp calls its top by name from main, so a
// co-simulation can swap exactly that call for the RTL; this header loads, packs and checks around it.
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden):
//   input.txt     np points, point_ptr and point_obs (sba_layout.hpp: each point's observations, numbered
//                 in an order unrelated to the points'), the point terms pt (9 per observation, as the
//                 camera blocks write them); a point that nobody sees, one seen 23 times, values exact in
//                 float. The call is the whole problem, so the records name the observations themselves.
//   expected.txt  v_ref (9 per point, row-major) and eps_b_ref (3 per point) from sums in long double
//                 (exact for these inputs but for the last rounding to double).
//
// Tolerance, u = unit roundoff of the top's scalar: an entry of point i with K_i observations is a sum of
// K_i given terms, added one after the other from 0 (K_i roundings), so |got - ref| <= gamma_(K_i) times
// the sum of the terms' magnitudes; the check allows (K_i + 1) u times that sum.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/point_blocks.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// CountDepth .. EpsBDepth: the m_axi depths of the top's bundles; every argument array is exactly its
// bundle's depth long, as a co-simulation requires. The object holds the arrays (MiB): make it static.
template <class T, int MaxPoints, int MaxTerms, int MaxObs, int CountDepth, int TermDepth, int PtDepth, int VDepth,
          int EpsBDepth>
struct PointBlocksHandoff {
  typedef lmhls::AxiWord512<T> Word;
  typedef lmhls::sba::PointBlocksWords<T> Wd;
  static_assert(CountDepth >= MaxPoints && TermDepth >= MaxTerms && PtDepth >= MaxObs * Wd::kTerm,
                "count, record and point-term bundle depths");
  static_assert(VDepth >= MaxPoints * Wd::kV && EpsBDepth >= MaxPoints, "V and eps_b bundle depths");

  explicit PointBlocksHandoff(const char* top) : verdict(top), top_(top) {}

  Verdict verdict;
  int n = 0;
  int counts[CountDepth], terms[TermDepth];
  Word pt[PtDepth], v[VDepth], eps_b[EpsBDepth];

  // Reads the golden input and packs it. False (with a FAIL line) if the golden data is unusable.
  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top_);
    if (!in_.load(dir + "/input.txt") || !out_.load(dir + "/expected.txt")) return false;
    double nd = 0;
    if (!in_.scalar("np", nd)) return false;
    n = static_cast<int>(nd);
    if (n < 1 || n > MaxPoints) {
      verdict.check(false, "golden sizes fit the top", fmt("np %g", nd));
      return false;
    }
    const std::vector<double>* pp = in_.get("point_ptr", n + 1L);
    const std::vector<double>* po = in_.get("point_obs");
    const std::vector<double>* tv = in_.get("pt");
    v_ref_ = out_.get("v_ref", 9L * n);
    e_ref_ = out_.get("eps_b_ref", 3L * n);
    if (!pp || !po || !tv || !v_ref_ || !e_ref_) return false;
    const long nobs = static_cast<long>(tv->size()) / 9;
    if (static_cast<long>(tv->size()) != 9 * nobs || nobs > MaxObs || nobs > MaxTerms || (*pp)[0] != 0 ||
        (*pp)[n] != static_cast<double>(po->size())) {
      verdict.check(false, "golden layout consistent and within the top's maxima",
                    fmt("%g observations", static_cast<double>(nobs)));
      return false;
    }
    for (double o : *po)
      if (o < 0 || o >= nobs) {
        verdict.check(false, "golden observation indices in range", fmt("%g", o));
        return false;
      }
    point_ptr_.assign(pp->begin(), pp->end());
    point_obs_.assign(po->begin(), po->end());
    pt_flat_.assign(tv->begin(), tv->end());  // converted to T once: the values the top sees
    lmhls::sba::pack_blocks<T, 9, MaxObs>(nobs, pt_flat_.data(), pt);
    lmhls::sba::pack_point_block_terms(0, n, lmhls::sba::point_block_lanes<T, lmhls::Kintex7Fpu200<T>>(),
                                       point_ptr_.data(), point_obs_.data(), counts, terms);
    fill_output_sentinel(v, VDepth);
    fill_output_sentinel(eps_b, EpsBDepth);
    return true;
  }

  // Checks the result of the top's call; returns the exit code.
  int finish(int status, const HeapCheck& heap) {
    verdict.check(status == 0, "status ok", "status " + std::to_string(status));
    std::vector<T> gv(9 * static_cast<std::size_t>(n)), ge(3 * static_cast<std::size_t>(n));
    lmhls::sba::unpack_blocks<T, 9, MaxPoints>(n, v, gv.data());
    lmhls::sba::unpack_blocks<T, 3, MaxPoints>(n, eps_b, ge.data());
    const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    const int upper[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    int bad_v = 0, bad_e = 0;
    for (int i = 0; i < n; ++i) {
      const int K = point_ptr_[i + 1] - point_ptr_[i];
      auto bound = [&](int e) {
        double abs_sum = 0;
        for (int k = point_ptr_[i]; k < point_ptr_[i + 1]; ++k)
          abs_sum += std::fabs(static_cast<double>(pt_flat_[9L * point_obs_[k] + e]));
        return (K + 1.0) * unit * abs_sum;
      };
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
          if (!(std::fabs(static_cast<double>(gv[9 * i + 3 * r + c]) - (*v_ref_)[9L * i + 3 * r + c]) <=
                bound(upper[r][c])))
            ++bad_v;
        if (!(std::fabs(static_cast<double>(ge[3 * i + r]) - (*e_ref_)[3L * i + r]) <= bound(6 + r))) ++bad_e;
      }
    }
    verdict.check(bad_v == 0, "every V entry within the rounding bound of the long-double reference",
                  std::to_string(bad_v) + " entries outside");
    verdict.check(bad_e == 0, "every eps_b entry within the rounding bound of the long-double reference",
                  std::to_string(bad_e) + " entries outside");
    long pad_v = 0, pad_e = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 9; k < Wd::kV * Word::kLanes; ++k)
        if (!(v[Wd::kV * i + k / Word::kLanes].v[k % Word::kLanes] == T(0))) ++pad_v;
      for (int k = 3; k < Word::kLanes; ++k)
        if (!(eps_b[i].v[k] == T(0))) ++pad_e;
    }
    check_output_words(verdict, pad_v, v, static_cast<long>(Wd::kV) * n, VDepth, "V");
    return finish_output_checks(verdict, pad_e, eps_b, n, EpsBDepth, "eps_b", heap);
  }

  int exit_code() const { return verdict.exit_code(); }

 private:
  const char* top_;
  GoldenFile in_, out_;
  const std::vector<double>* v_ref_ = nullptr;
  const std::vector<double>* e_ref_ = nullptr;
  std::vector<int> point_ptr_, point_obs_;
  std::vector<T> pt_flat_;
};

}  // namespace handoff
}  // namespace lmhls
