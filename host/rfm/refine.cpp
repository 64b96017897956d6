// Host wrapper of the RFM kernel (see refine.hpp).
#include "host/rfm/refine.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/rfm/rfm_cycle_model.hpp"
#include "hls/rfm/rfm_kernel.hpp"
#include "host/common/errors.hpp"
#include "host/common/simd_clones.hpp"
#include "host/device/rfm_top.hpp"
#include "host/rfm/hartley_normalization.hpp"

namespace lmhls {
namespace {

// Matches the host instance of the kernel can hold (on-chip storage in hardware; here it sizes the
// kernel's stack arrays, about 0.6 MB in double).
constexpr int kHostMaxMatches = 4096;

const char* status_name(LmStatus s) {
  switch (s) {
    case LmStatus::kConverged: return "converged";
    case LmStatus::kMaxIterations: return "max_iterations";
    case LmStatus::kSingular: return "singular";
    case LmStatus::kNonFiniteInput: return "non_finite_input";
    case LmStatus::kInvalidSize: return "invalid_size";
  }
  return "unknown";
}

// The stream kernel's C-simulation is compiled for the baseline and for AVX2 (host/common/simd_clones.hpp).
template <class T>
using HostTraits = RfmTraits<T, Kintex7Fpu200<T>>;

LMHLS_SIMD_CLONES RfmResult<double> stream_kernel_double(const double (*m)[4], int n, const double* F_init,
                                                          const RfmParams<double>& p, double* F_out) {
  return rfm_lm_kernel<double, kHostMaxMatches, RfmArch::kStream, HostTraits<double>>(m, n, F_init, p, F_out);
}

LMHLS_SIMD_CLONES RfmResult<float> stream_kernel_float(const float (*m)[4], int n, const float* F_init,
                                                        const RfmParams<float>& p, float* F_out) {
  return rfm_lm_kernel<float, kHostMaxMatches, RfmArch::kStream, HostTraits<float>>(m, n, F_init, p, F_out);
}

template <class T, RfmArch A>
struct KernelCall {
  static RfmResult<T> run(const T (*m)[4], int n, const T* F_init, const RfmParams<T>& p, T* F_out) {
    return rfm_lm_kernel<T, kHostMaxMatches, A, HostTraits<T>>(m, n, F_init, p, F_out);
  }
};
template <>
struct KernelCall<double, RfmArch::kStream> {
  static RfmResult<double> run(const double (*m)[4], int n, const double* F_init, const RfmParams<double>& p,
                               double* F_out) {
    return stream_kernel_double(m, n, F_init, p, F_out);
  }
};
template <>
struct KernelCall<float, RfmArch::kStream> {
  static RfmResult<float> run(const float (*m)[4], int n, const float* F_init, const RfmParams<float>& p,
                              float* F_out) {
    return stream_kernel_float(m, n, F_init, p, F_out);
  }
};

template <class T, RfmArch A>
void run_kernel(const Normalization& norm, const Eigen::Matrix3d& F_n, const RefineOptions& options,
                RefineResult& out, Eigen::Matrix3d& F_refined_n) {
  using Fpu = Kintex7Fpu200<T>;
  const int n = static_cast<int>(norm.normalized.size());
  // Only the n rows the kernel reads (load_match_rows never touches rows >= n): zeroing the full
  // kHostMaxMatches x 4 buffer cost more than a whole refinement of 20 matches.
  std::vector<T> flat(static_cast<std::size_t>(n) * 4);
  auto* matches = reinterpret_cast<T(*)[4]>(flat.data());
  for (int i = 0; i < n; ++i) {
    const Match& p = norm.normalized[static_cast<std::size_t>(i)];
    matches[i][0] = T(p.x1);
    matches[i][1] = T(p.y1);
    matches[i][2] = T(p.x2);
    matches[i][3] = T(p.y2);
  }
  T F_init[9], F_out[9];
  const double scale = F_n.cwiseAbs().maxCoeff();
  for (int k = 0; k < 9; ++k) F_init[k] = T(F_n(k / 3, k % 3) / scale);

  RfmParams<T> params;
  params.residual = options.residual;
  params.weight1 = T(1.0 / (norm.scale1 * norm.scale1));
  params.weight2 = T(1.0 / (norm.scale2 * norm.scale2));
  params.lm.max_iterations = options.max_iterations;
  // Initial damping mu_0 = tau max diag(A). The seed keeps its Table 1 value (1e-3). The stream
  // architecture starts from the normalised 8-point F, which Madsen, Nielsen & Tingleff (2004, §3.2)
  // class as "a good approximation to x*", for which they advise tau = 1e-6: the first steps are then
  // nearly Gauss-Newton instead of being damped over ~5 iterations, and a poor start still raises mu
  // after the first rejected step (stage 6 doubles nu).
  params.lm.tau = A == RfmArch::kStream ? T(1e-6) : T(1e-3);
  params.lm.solver = options.solver;
  params.lm.loss = options.loss;
  params.lm.loss_scale = T(options.loss_scale_px);

  const bool single = sizeof(T) == 4;
  const RfmResult<T> r = options.device.backend == device::Backend::kTemplate
                             ? KernelCall<T, A>::run(matches, n, F_init, params, F_out)
                             : device::run_rfm_top<T>(options.device, device::rfm_top_for(A, single, options.device.part), matches, n,
                                                      F_init, params, F_out);
  out.status = status_name(r.lm.status);
  out.iterations = r.lm.counters.iterations;
  out.case1 = r.lm.counters.case1;
  out.case2 = r.lm.counters.case2;
  for (int k = 0; k < 9; ++k) F_refined_n(k / 3, k % 3) = double(F_out[k]);

  // Priced as the shipped top that holds the n matches runs its loops (its kMatchII); past every top's
  // MaxMatches, as the design of a top of this architecture and precision would (II 1 with none listed).
  const device::RfmTop* top = device::rfm_top_holding(A, single, options.device.part, n);
  const device::RfmTop* design = top ? top : device::rfm_top_holding(A, single, options.device.part, 0);
  const int match_ii = design ? design->match_ii : 1;
  const RfmCycleEstimate est = device::with_part_memory(options.device.part, [&](auto mem) {
    return rfm_cycle_estimate<T, A, Fpu, decltype(mem)>(n, r.lm.counters.case1, r.lm.counters.case2, params.residual,
                                                        params.lm.loss, match_ii);
  });
  const device::PartSpec part = device::part_spec(options.device.part);
  HwModel& hw = out.hw_model;
  hw.arch = A == RfmArch::kSeed ? "seed" : "stream";
  hw.precision = sizeof(T) == 4 ? "float" : "double";
  hw.clock_mhz = Fpu::kClockMHz;
  hw.cycles = est.total;
  hw.latency_ms = double(est.total) / (Fpu::kClockMHz * 1e3);
  hw.dsp_estimate = est.dsp;
  hw.part = part.part;
  hw.part_dsp = part.dsp48;
  hw.fits_part = est.dsp <= part.dsp48;
  for (int s = 0; s < kRfmStageCount; ++s) hw.per_stage.emplace_back(kRfmStageNames[s], est.per_stage[s]);
  hw.backend = device::backend_name(options.device.backend);
  if (top) {
    const device::TransferBytes moved = device::rfm_top_transfer_bytes<T>(*top, n, params);
    hw.top = top->name;
    hw.to_device_bytes = moved.to_device;
    hw.from_device_bytes = moved.from_device;
    hw.transfer_ms = 1e3 * (device::host_link_seconds(part, moved.to_device) +
                            device::host_link_seconds(part, moved.from_device));
    hw.call_overhead_ms = 1e3 * part.call_overhead_s;
    hw.end_to_end_ms = hw.latency_ms + hw.transfer_ms + hw.call_overhead_ms;
  }
}

// sum_i rho(f_i^2), the kernel's cost (robust_loss.hpp) in pixels, in double.
double lm_objective(const std::vector<double>& residuals_px, const RefineOptions& options) {
  double sum = 0;
  for (double f : residuals_px) sum += robust_rho(options.loss, f * f, options.loss_scale_px);
  return sum;
}

}  // namespace

double refine_objective(const Eigen::Matrix3d& F, const std::vector<Match>& matches, const RefineOptions& options) {
  return lm_objective(fundamental_residuals_px(F, matches, options.residual), options);
}

int refine_max_matches() { return kHostMaxMatches; }

Eigen::Matrix3d canonical_fundamental(const Eigen::Matrix3d& F) {
  // Entries below about 1e-154 or above 1e154 under- or overflow when squared (the matches' scales reach
  // F through the Hartley matrices): then the norm is taken of F scaled by its largest entry.
  double norm = F.norm();
  if (!(norm > 1e-150 && norm < 1e150)) {
    const double big = F.cwiseAbs().maxCoeff();
    norm = big > 0 && std::isfinite(big) ? big * (F / big).norm() : big;
  }
  if (!(norm > 0) || !std::isfinite(norm)) return F;
  Eigen::Matrix3d G = F / norm;
  Eigen::Index r, c;
  G.cwiseAbs().maxCoeff(&r, &c);
  if (G(r, c) < 0) G = -G;
  return G;
}

std::vector<double> fundamental_residuals_px(const Eigen::Matrix3d& F, const std::vector<Match>& matches,
                                             RfmResidual kind) {
  // Plain scalar arithmetic over the matches (no per-match Eigen temporaries, no push_back) so the loop
  // vectorises: it runs twice per refinement and was a quarter of the C-simulation wall time.
  const std::size_t n = matches.size();
  std::vector<double> out(n);
  const double f00 = F(0, 0), f01 = F(0, 1), f02 = F(0, 2), f10 = F(1, 0), f11 = F(1, 1), f12 = F(1, 2);
  const double f20 = F(2, 0), f21 = F(2, 1), f22 = F(2, 2);
  const bool sampson = kind == RfmResidual::kSampson;
  const Match* m = matches.data();
  double* o = out.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double x1 = m[i].x1, y1 = m[i].y1, x2 = m[i].x2, y2 = m[i].y2;
    const double l2x = f00 * x1 + f01 * y1 + f02, l2y = f10 * x1 + f11 * y1 + f12, l2z = f20 * x1 + f21 * y1 + f22;
    const double l1x = f00 * x2 + f10 * y2 + f20, l1y = f01 * x2 + f11 * y2 + f21;
    const double r = std::abs(x2 * l2x + y2 * l2y + l2z);
    const double n1 = l1x * l1x + l1y * l1y, n2 = l2x * l2x + l2y * l2y;
    const double sym = r * std::sqrt(1.0 / n1 + 1.0 / n2), sam = r / std::sqrt(n1 + n2);
    o[i] = sampson ? sam : sym;
  }
  return out;
}

double rms(const std::vector<double>& values) {
  if (values.empty()) return 0;
  double s = 0;
  for (double v : values) s += v * v;
  return std::sqrt(s / double(values.size()));
}

RefineResult refine_fundamental(const std::vector<Match>& matches, const Eigen::Matrix3d& F_init,
                                const RefineOptions& options) {
  const int n = static_cast<int>(matches.size());
  if (n < kRfmMinMatches)
    fail(ExitCode::kTooFewData, "refinement needs at least 8 matches, got " + std::to_string(n));
  if (n > kHostMaxMatches)
    fail(ExitCode::kTooFewData, std::to_string(n) + " matches exceed the kernel maximum of " +
                                    std::to_string(kHostMaxMatches));
  if (!F_init.allFinite() || !(F_init.norm() > 0))
    fail(ExitCode::kInputMalformed, "initial F is zero or not finite");
  if (options.max_iterations < 1 || options.max_iterations > 100000)
    fail(ExitCode::kUsage, "--max-iterations must be in [1, 100000]");
  if (options.loss != RobustLoss::kNone && !(options.loss_scale_px > 0 && std::isfinite(options.loss_scale_px)))
    fail(ExitCode::kUsage, "--loss-scale must be a positive number of pixels");

  const Normalization norm = hartley_normalize(matches);
  const Eigen::Matrix3d F_n = normalize_fundamental(F_init, norm);

  RefineResult result;
  result.matches = n;
  result.arch = options.arch == RfmArch::kSeed ? "seed" : "stream";
  result.precision = options.precision == Precision::kFloat ? "float" : "double";
  result.residual = options.residual;
  result.loss = options.loss;
  result.loss_scale_px = options.loss == RobustLoss::kNone ? 0.0 : options.loss_scale_px;
  const std::vector<double> initial_residuals = fundamental_residuals_px(F_init, matches, options.residual);
  result.rms_initial_px = rms(initial_residuals);
  result.objective_initial = lm_objective(initial_residuals, options);

  Eigen::Matrix3d F_refined_n = Eigen::Matrix3d::Zero();
  const bool flt = options.precision == Precision::kFloat;
  if (options.arch == RfmArch::kSeed) {
    if (flt) run_kernel<float, RfmArch::kSeed>(norm, F_n, options, result, F_refined_n);
    else run_kernel<double, RfmArch::kSeed>(norm, F_n, options, result, F_refined_n);
  } else {
    if (flt) run_kernel<float, RfmArch::kStream>(norm, F_n, options, result, F_refined_n);
    else run_kernel<double, RfmArch::kStream>(norm, F_n, options, result, F_refined_n);
  }
  if (result.status == "non_finite_input" || result.status == "invalid_size")
    fail(ExitCode::kKernelFailure, "the kernel rejected its input (" + result.status + ")");
  result.F = canonical_fundamental(denormalize_fundamental(F_refined_n, norm));
  result.residuals_px = fundamental_residuals_px(result.F, matches, options.residual);
  result.rms_final_px = rms(result.residuals_px);
  result.objective_final = lm_objective(result.residuals_px, options);
  return result;
}

}  // namespace lmhls
