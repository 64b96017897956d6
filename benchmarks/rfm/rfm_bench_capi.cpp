// A minimal C interface to lmhls::refine_fundamental for scripts/bench_rfm_vs_poselib.py, which times it
// and PoseLib's refine_fundamental from Python through ctypes, in one process, on the same data. Both
// sides then pay one foreign-function call per refinement (ctypes here, pybind11 for PoseLib).
// Not an installed API: it exists for the benchmark only.
#include <cstdint>
#include <vector>

#include "host/common/errors.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

extern "C" {

// The synthetic problem of the tests (0.5 px noise, seed = n): pixel matches x1 y1 x2 y2 (n x 4,
// row-major) and the normalised 8-point start F0 (row-major). Returns 0, or 1 on bad input.
int lmhls_bench_problem(int n, double* matches, double* F0) {
  if (n < 8) return 1;
  lmhls::TwoViewSpec spec;
  spec.matches = n;
  spec.seed = static_cast<std::uint64_t>(n);
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  for (int i = 0; i < n; ++i) {
    const lmhls::Match& m = tv.noisy[static_cast<std::size_t>(i)];
    matches[4 * i] = m.x1;
    matches[4 * i + 1] = m.y1;
    matches[4 * i + 2] = m.x2;
    matches[4 * i + 3] = m.y2;
  }
  const Eigen::Matrix3d F = lmhls::eight_point_fundamental(tv.noisy);
  for (int k = 0; k < 9; ++k) F0[k] = F(k / 3, k % 3);
  return 0;
}

// One refinement with the CLI's defaults (stream architecture), residual 0 symmetric / 1 Sampson,
// precision 0 double / 1 float. F_out row-major (canonical scale); info = {iterations, case1, case2}.
// Returns 0 when converged, 1 otherwise, 2 on an error.
int lmhls_bench_refine(const double* matches, int n, const double* F0, int residual, int precision, double* F_out,
                       int* info) {
  try {
    std::vector<lmhls::Match> m(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      m[static_cast<std::size_t>(i)] = {matches[4 * i], matches[4 * i + 1], matches[4 * i + 2], matches[4 * i + 3]};
    Eigen::Matrix3d F;
    for (int k = 0; k < 9; ++k) F(k / 3, k % 3) = F0[k];
    lmhls::RefineOptions o;
    o.residual = residual == 1 ? lmhls::RfmResidual::kSampson : lmhls::RfmResidual::kSymmetric;
    o.precision = precision == 1 ? lmhls::Precision::kFloat : lmhls::Precision::kDouble;
    const lmhls::RefineResult r = lmhls::refine_fundamental(m, F, o);
    for (int k = 0; k < 9; ++k) F_out[k] = r.F(k / 3, k % 3);
    info[0] = r.iterations;
    info[1] = r.case1;
    info[2] = r.case2;
    return r.status == "converged" ? 0 : 1;
  } catch (const std::exception&) {
    return 2;
  }
}

}  // extern "C"
