// The RFM kernel fed arbitrary match sets, finite or not: rfm_lm_kernel directly (both architectures, both
// precisions, every residual, loss and solver), and the host wrapper refine_fundamental on the same data.
//
// Input layout: a configuration byte, an iteration byte, a count byte, then per value a tag byte choosing
// how the next bytes become the value (raw IEEE bits, so NaN, Inf, subnormals and huge values appear; a
// small integer; or a 16-bit fixed-point number), for n matches x 4 coordinates and the 9 entries of F_init.
//
// Properties (hls/rfm/rfm_kernel.hpp, host/rfm/refine.hpp):
//  - the status is one of the documented LmStatus codes; kInvalidSize exactly when n is outside [8, Max];
//  - F_out is always finite, and all zeros for kInvalidSize / kNonFiniteInput;
//  - a converged (or iteration-limited) F is non-zero and rank 2: sigma_3 <= 64 eps_T sigma_1 (F_out is
//    built as U diag(s1, s2, 0) V^T in T, so sigma_3 is rounding of that product: a few eps_T sigma_1);
//  - the host wrapper either throws a documented UserError (classes 1, 4, 5, 6) or returns a status of
//    converged / max_iterations / singular with F finite, unit Frobenius norm (to 1e-12) and its largest
//    entry positive.
#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <vector>

#include "fuzz/harness/fuzz_common.hpp"
#include "hls/rfm/rfm_kernel.hpp"
#include "host/rfm/refine.hpp"

using namespace lmhls;

namespace {

constexpr int kMax = 32;

double value(fuzz::Bytes& in) {
  const std::uint8_t tag = in.byte();
  switch (tag % 4) {
    case 0: return in.raw<double>();
    case 1: return double(static_cast<std::int8_t>(in.byte()));
    default: return double(in.raw<std::int16_t>()) / 64.0;
  }
}

template <class T, RfmArch A>
void run_kernel(const std::vector<double>& flat, int n, const double F0[9], const RfmParams<T>& params) {
  static T matches[kMax][4];
  for (int i = 0; i < kMax; ++i)
    for (int c = 0; c < 4; ++c) matches[i][c] = i < n ? T(flat[4 * i + c]) : T(0);
  T F_init[9], F_out[9];
  for (int k = 0; k < 9; ++k) F_init[k] = T(F0[k]);
  const RfmResult<T> r = rfm_lm_kernel<T, kMax, A>(matches, n, F_init, params, F_out);
  const int s = static_cast<int>(r.lm.status);
  if (std::getenv("LMHLS_FUZZ_VERBOSE"))
    std::fprintf(stderr, "kernel: n %d, %s %s, status %d after %d iterations, cost %g -> %g\n", n,
                 A == RfmArch::kSeed ? "seed" : "stream", sizeof(T) == 4 ? "float" : "double", s,
                 r.lm.counters.iterations, double(r.lm.cost_initial), double(r.lm.cost_final));
  FUZZ_CHECK(s >= 0 && s <= 4, "undocumented status %d", s);
  FUZZ_CHECK((r.lm.status == LmStatus::kInvalidSize) == (n < kRfmMinMatches || n > kMax), "size check, n = %d", n);
  for (int k = 0; k < 9; ++k) FUZZ_CHECK(std::isfinite(double(F_out[k])), "non-finite F_out, status %d", s);
  if (r.lm.status == LmStatus::kInvalidSize || r.lm.status == LmStatus::kNonFiniteInput) {
    for (int k = 0; k < 9; ++k) FUZZ_CHECK(F_out[k] == T(0), "F_out not cleared, status %d", s);
    return;
  }
  if (r.lm.status == LmStatus::kConverged || r.lm.status == LmStatus::kMaxIterations) {
    Eigen::Matrix3d F;
    for (int k = 0; k < 9; ++k) F(k / 3, k % 3) = double(F_out[k]);
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
    FUZZ_CHECK(sv(0) > 0, "zero F with status %d", s);
    const double eps = std::numeric_limits<T>::epsilon();
    FUZZ_CHECK(sv(2) <= 64 * eps * sv(0), "not rank 2: s3/s1 = %g (status %d, %s)", sv(2) / sv(0), s,
               sizeof(T) == 4 ? "float" : "double");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const std::uint8_t config = in.byte();
  const int iterations = 1 + in.byte() % 12;  // enough to converge from a near seed, cheap enough to run 10^6
  const int n = in.byte() % (kMax + 8);
  std::vector<double> flat(4 * std::size_t(n));
  for (double& v : flat) v = value(in);
  double F0[9];
  for (double& v : F0) v = value(in);

  RfmParams<double> pd;
  pd.residual = (config & 1) ? RfmResidual::kSampson : RfmResidual::kSymmetric;
  pd.lm.max_iterations = iterations;
  pd.lm.solver = (config & 2) ? LmSolver::kRowReduction : LmSolver::kLdlt;
  pd.lm.loss = static_cast<RobustLoss>((config >> 2) % 3);
  pd.lm.loss_scale = 0.5 + (config >> 4);
  if (config & 0x80) {  // pixel weights as the host sets them, from the data
    pd.weight1 = std::abs(value(in));
    pd.weight2 = std::abs(value(in));
  }
  RfmParams<float> pf;
  pf.residual = pd.residual;
  pf.weight1 = float(pd.weight1);
  pf.weight2 = float(pd.weight2);
  pf.lm.max_iterations = iterations;
  pf.lm.solver = pd.lm.solver;
  pf.lm.loss = pd.lm.loss;
  pf.lm.loss_scale = float(pd.lm.loss_scale);
  const bool seed = config & 0x40, flt = config & 0x20;
  if (seed) {
    if (flt) run_kernel<float, RfmArch::kSeed>(flat, n, F0, pf);
    else run_kernel<double, RfmArch::kSeed>(flat, n, F0, pd);
  } else {
    if (flt) run_kernel<float, RfmArch::kStream>(flat, n, F0, pf);
    else run_kernel<double, RfmArch::kStream>(flat, n, F0, pd);
  }

  // The host wrapper on the same data (pixels; it normalises first).
  std::vector<Match> matches(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) matches[i] = {flat[4 * i], flat[4 * i + 1], flat[4 * i + 2], flat[4 * i + 3]};
  Eigen::Matrix3d F_init;
  for (int k = 0; k < 9; ++k) F_init(k / 3, k % 3) = F0[k];
  RefineOptions o;
  o.arch = seed ? RfmArch::kSeed : RfmArch::kStream;
  o.precision = flt ? Precision::kFloat : Precision::kDouble;
  o.residual = (config & 1) ? RfmResidual::kSampson : RfmResidual::kSymmetric;
  o.loss = static_cast<RobustLoss>((config >> 2) % 3);
  o.loss_scale_px = pd.lm.loss_scale;
  o.solver = (config & 2) ? LmSolver::kRowReduction : LmSolver::kLdlt;
  o.max_iterations = iterations;
  try {
    const RefineResult r = refine_fundamental(matches, F_init, o);
    if (std::getenv("LMHLS_FUZZ_VERBOSE"))
      std::fprintf(stderr, "host: status %s, rms %g -> %g px\n", r.status.c_str(), r.rms_initial_px, r.rms_final_px);
    FUZZ_CHECK(r.status == "converged" || r.status == "max_iterations" || r.status == "singular", "status %s",
               r.status.c_str());
    FUZZ_CHECK(r.F.allFinite(), "non-finite F from the host wrapper (status %s)", r.status.c_str());
    FUZZ_CHECK(std::abs(r.F.norm() - 1.0) <= 1e-12, "F not unit norm: %.17g", r.F.norm());
    Eigen::Index row, col;
    r.F.cwiseAbs().maxCoeff(&row, &col);
    FUZZ_CHECK(r.F(row, col) > 0, "largest entry of F not positive");
  } catch (const UserError& e) {
    fuzz::check_message(e, "", {ExitCode::kKernelFailure, ExitCode::kInputMalformed, ExitCode::kTooFewData,
                                ExitCode::kDegenerate});
  }
  return 0;
}
