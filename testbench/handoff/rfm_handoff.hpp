// Vendor-style C-simulation testbench of the RFM LM tops (hls/tops/rfm_lm_*.cpp).
//
// Golden data (data/golden/<top>/, written by lmhls_handoff_golden from an independent Eigen reference):
//   input.txt     matches (n x 4, Hartley-normalised), f_init (9), weights (w1 w2), the LM settings
//   expected.txt  cost_initial (cost at the rank-2 projection of f_init), f_ref (9, unit Frobenius norm, largest entry > 0) and
//                 cost_ref: the minimum of the same objective found by Eigen's Levenberg-Marquardt
//                 (MINPACK) in double, from the same start.
// The objective is cost(F) = sum_i f_i^2 with f_i the weighted symmetric epipolar distance of
// hls/rfm/rfm_residual.hpp over rank-2 F; this file evaluates it again in double, independently.
//
// Tolerances (u = unit roundoff of the top's scalar: 2^-24 float, 2^-53 double; n = matches):
//  * cost at f_init, kernel vs double: each f_i^2 carries a relative error of a few tens of u (about 30
//    operations), the sum adds n u  ->  (32 + n) u relative.
//  * F at the minimum: the cost is flat to first order there, so a minimiser that evaluates it with
//    relative rounding u locates the minimiser to O(sqrt(u)) (times a conditioning factor; 10 is ample
//    for these well-conditioned synthetic problems)  ->  ||F - f_ref||_F <= 10 sqrt(u) for unit-norm F
//    (float 2.4e-3, double 1.5e-7). The double reference's own error is O(sqrt(2^-53)), negligible for
//    float and included in the factor for double.
//  * cost at the kernel's F vs cost_ref: second order in the F error, so O(u) relative; with the same
//    factor squared  ->  100 (32 + n) u relative, both ways (a kernel far BELOW cost_ref means the golden
//    reference is not a minimum, which must fail too).
//  * rank 2: det(F) for unit-norm F is sigma_1 sigma_2 sigma_3 <= sigma_3 / sigma_1; the kernel builds
//    rank 2 exactly in exact arithmetic, so |det| <= 100 u.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hls/rfm/rfm_match_buffer.hpp"

#include "hls/tops/rfm_lm_top_interface.hpp"
#include "testbench/handoff/handoff_common.hpp"

namespace lmhls {
namespace handoff {

// Weighted residual of hls/rfm/rfm_residual.hpp, written again in double (kind 0 symmetric, 1 Sampson).
inline double rfm_residual(const double F[9], const double m[4], int kind, double w1, double w2) {
  const double x1 = m[0], y1 = m[1], x2 = m[2], y2 = m[3];
  const double l2x = F[0] * x1 + F[1] * y1 + F[2];
  const double l2y = F[3] * x1 + F[4] * y1 + F[5];
  const double l2z = F[6] * x1 + F[7] * y1 + F[8];
  const double l1x = F[0] * x2 + F[3] * y2 + F[6];
  const double l1y = F[1] * x2 + F[4] * y2 + F[7];
  const double r = x2 * l2x + y2 * l2y + l2z;
  const double n1 = l1x * l1x + l1y * l1y, n2 = l2x * l2x + l2y * l2y;
  if (kind == 1) return r / std::sqrt(n1 / w1 + n2 / w2);
  return r * std::sqrt(w1 / n1 + w2 / n2);
}

inline double rfm_cost(const double F[9], const std::vector<double>& matches, int n, int kind, double w1,
                       double w2) {
  double c = 0;
  for (int i = 0; i < n; ++i) {
    const double f = rfm_residual(F, &matches[static_cast<std::size_t>(4 * i)], kind, w1, w2);
    c += f * f;
  }
  return c;
}


// The testbench of one RFM top: load() reads the golden data into the top's arguments, main() calls the
// top directly with them, finish() checks the results.
template <class T, int MaxMatches>
struct RfmHandoff {
  static constexpr int kWords = rfm_match_words<T>(MaxMatches);

  explicit RfmHandoff(const char* top_name) : top(top_name), verdict(top_name) {}

  const char* top;
  Verdict verdict;
  GoldenFile in, out;
  const std::vector<double>* matches = nullptr;
  const std::vector<double>* weights = nullptr;
  const std::vector<double>* f_ref = nullptr;
  double cost_initial_ref = 0, cost_ref = 0;
  // Top-level arguments, sized as the m_axi depths say (a vendor co-simulation copies `depth` words).
  RfmMatchWord<T> m[kWords];
  T f0[tops::kRfmFWords] = {}, f_out[tops::kRfmFWords] = {}, costs[tops::kRfmCostWords] = {};
  int counters[tops::kRfmCounterWords] = {};
  int n = 0, residual = 0, solver = 0, loss = 0, max_iterations = 0;
  T w1 = T(0), w2 = T(0), loss_scale = T(0), tau = T(0), epsilon = T(0), fd_step = T(0);

  int exit_code() const { return verdict.exit_code(); }

  bool load(int argc, char** argv) {
    const std::string dir = golden_dir(argc, argv, top);
    if (!in.load(dir + "/input.txt") || !out.load(dir + "/expected.txt")) return false;
    matches = in.get("matches");
    const std::vector<double>* f_init = in.get("f_init", 9);
    weights = in.get("weights", 2);
    f_ref = out.get("f_ref", 9);
    double v_residual = 0, v_solver = 0, v_loss = 0, v_loss_scale = 0, v_tau = 0, v_epsilon = 0, v_max = 0,
           v_fd = 0;
    const bool ok = matches && f_init && weights && f_ref && in.scalar("residual", v_residual) &&
                    in.scalar("solver", v_solver) && in.scalar("loss", v_loss) &&
                    in.scalar("loss_scale", v_loss_scale) && in.scalar("tau", v_tau) &&
                    in.scalar("epsilon", v_epsilon) && in.scalar("max_iterations", v_max) &&
                    in.scalar("fd_relative_step", v_fd) && out.scalar("cost_initial", cost_initial_ref) &&
                    out.scalar("cost_ref", cost_ref);
    if (!ok) return false;
    n = static_cast<int>(matches->size() / 4);
    if (matches->size() % 4 != 0 || n < 8 || n > MaxMatches) {
      verdict.check(false, "golden input size", std::to_string(matches->size()) + " match values for a top of " +
                                                    std::to_string(MaxMatches) + " matches");
      return false;
    }
    // The rows in 512-bit words, packed by the function the host's device layer sends them with.
    pack_match_words<T>(reinterpret_cast<const double(*)[4]>(matches->data()), n, m, kWords);
    for (int k = 0; k < 9; ++k) f0[k] = static_cast<T>((*f_init)[static_cast<std::size_t>(k)]);
    w1 = static_cast<T>((*weights)[0]);
    w2 = static_cast<T>((*weights)[1]);
    residual = static_cast<int>(v_residual);
    solver = static_cast<int>(v_solver);
    loss = static_cast<int>(v_loss);
    loss_scale = static_cast<T>(v_loss_scale);
    tau = static_cast<T>(v_tau);
    epsilon = static_cast<T>(v_epsilon);
    max_iterations = static_cast<int>(v_max);
    fd_step = static_cast<T>(v_fd);
    return true;
  }

  int finish(int status, const HeapCheck& heap) {
    const double u = std::ldexp(1.0, -std::numeric_limits<T>::digits);
    verdict.check(status == 0 || status == 1, "status converged or max_iterations",
                  "status " + std::to_string(status) + ", " + std::to_string(counters[0]) + " iterations (" +
                      std::to_string(counters[1]) + " case 1, " + std::to_string(counters[2]) + " case 2)");

    const double eval_tol = (32.0 + n) * u;
    const double init_err =
        std::fabs(static_cast<double>(costs[tops::kRfmCostInitial]) - cost_initial_ref) / cost_initial_ref;
    verdict.check(init_err <= eval_tol, "kernel cost at f_init equals the double reference",
                  fmt("relative difference %.3g, tolerance %.3g", init_err, eval_tol));

    double F[9], norm = 0;
    for (int k = 0; k < 9; ++k) {
      F[k] = static_cast<double>(f_out[k]);
      norm += F[k] * F[k];
    }
    norm = std::sqrt(norm);
    if (!(norm > 0) || !std::isfinite(norm)) {
      verdict.check(false, "F_out finite and non-zero", fmt("||F|| = %g", norm));
      return verdict.exit_code();
    }
    double dot = 0;
    for (int k = 0; k < 9; ++k) dot += F[k] * (*f_ref)[static_cast<std::size_t>(k)];
    const double sign = dot < 0 ? -1.0 : 1.0;
    double diff = 0;
    for (int k = 0; k < 9; ++k) {
      F[k] *= sign / norm;
      const double d = F[k] - (*f_ref)[static_cast<std::size_t>(k)];
      diff += d * d;
    }
    diff = std::sqrt(diff);
    const double f_tol = 10.0 * std::sqrt(u);
    verdict.check(diff <= f_tol, "F equals the reference minimiser (unit norm, up to sign)",
                  fmt("||F - f_ref|| = %.3g, tolerance %.3g", diff, f_tol));

    const double cost = rfm_cost(F, *matches, n, residual, (*weights)[0], (*weights)[1]);
    const double cost_tol = 100.0 * (32.0 + n) * u;
    const double cost_err = std::fabs(cost - cost_ref) / cost_ref;
    verdict.check(cost_err <= cost_tol, "cost at the kernel's F equals the reference minimum",
                  fmt("cost %.12g vs %.12g, relative %.3g", cost, cost_ref, cost_err) +
                      fmt(", tolerance %.3g", cost_tol));

    // The kernel reports its cost for its own (unnormalised) F; the cost is scale-invariant.
    const double reported_err = std::fabs(static_cast<double>(costs[tops::kRfmCostFinal]) - cost) / cost;
    verdict.check(reported_err <= eval_tol, "kernel's reported final cost matches its F",
                  fmt("relative difference %.3g, tolerance %.3g", reported_err, eval_tol));

    const double det = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
                       F[2] * (F[3] * F[7] - F[4] * F[6]);
    verdict.check(std::fabs(det) <= 100.0 * u, "F has rank 2",
                  fmt("|det F| = %.3g for unit-norm F, tolerance %.3g", std::fabs(det), 100.0 * u));
    check_no_heap(verdict, heap);
    return verdict.exit_code();
  }
};

}  // namespace handoff
}  // namespace lmhls
