// Instantiates the RFM LM kernel from the installed headers (lmhls::kernels, C++14) and runs it in
// C-simulation on a noise-free two-view set: 40 points seen by two cameras related by a pure translation
// t, so F = [t]_x and every match satisfies x2^T F x1 = 0 exactly. The start is F perturbed by up to 5 %
// per entry. Exit 0 only if the kernel converges and drives the RMS symmetric epipolar distance from the
// perturbed start (about 3e-2 here) below 1e-6. Noise-free data has an exact solution; the kernel stops
// when its step falls under the seed's epsilon = 1e-8, which leaves the residual near 1e-10 here, so 1e-6
// has four orders of margin either way and a kernel that did not refine could not meet it.
#include <cmath>
#include <cstdio>

#include "hls/rfm/rfm_kernel.hpp"

namespace {

constexpr int kMax = 64;
constexpr int kN = 40;

double rms_symmetric(const double m[kMax][4], const double F[9]) {
  double sum = 0;
  for (int i = 0; i < kN; ++i) {
    const double x1[3] = {m[i][0], m[i][1], 1}, x2[3] = {m[i][2], m[i][3], 1};
    double l2[3], l1[3];
    for (int r = 0; r < 3; ++r) {
      l2[r] = F[3 * r] * x1[0] + F[3 * r + 1] * x1[1] + F[3 * r + 2];
      l1[r] = F[r] * x2[0] + F[3 + r] * x2[1] + F[6 + r];
    }
    const double e = x2[0] * l2[0] + x2[1] * l2[1] + l2[2];
    const double d2 = e * e * (1 / (l1[0] * l1[0] + l1[1] * l1[1]) + 1 / (l2[0] * l2[0] + l2[1] * l2[1]));
    sum += d2;
  }
  return std::sqrt(sum / kN);
}

}  // namespace

int main() {
  const double t[3] = {1.0, 0.2, 0.1};
  static double matches[kMax][4];
  unsigned state = 12345u;  // small LCG: deterministic, no <random> needed
  auto uniform = [&state]() {
    state = state * 1664525u + 1013904223u;
    return double(state >> 8) / double(1u << 24);
  };
  for (int i = 0; i < kN; ++i) {
    const double X = uniform() * 2 - 1, Y = uniform() * 2 - 1, Z = 2 + 3 * uniform();
    matches[i][0] = X / Z;
    matches[i][1] = Y / Z;
    matches[i][2] = (X + t[0]) / (Z + t[2]);
    matches[i][3] = (Y + t[1]) / (Z + t[2]);
  }
  // F = [t]_x: x2 ~ x1 + t/Z in homogeneous form, so x2^T [t]_x x1 = 0.
  const double F_true[9] = {0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0};
  double F_init[9], F_out[9];
  for (int k = 0; k < 9; ++k) F_init[k] = F_true[k] + 0.05 * (uniform() - 0.5) * 2 * 0.5;

  lmhls::RfmParams<double> params;
  const lmhls::RfmResult<double> r =
      lmhls::rfm_lm_kernel<double, kMax, lmhls::RfmArch::kStream>(matches, kN, F_init, params, F_out);
  const double before = rms_symmetric(matches, F_init), after = rms_symmetric(matches, F_out);
  std::printf("kernel_consumer: status %d, %d iterations, rms %.3e -> %.3e\n", int(r.lm.status),
              r.lm.counters.iterations, before, after);
  const bool ok = r.lm.status == lmhls::LmStatus::kConverged && before > 1e-3 && after < 1e-6;
  if (!ok) std::printf("kernel_consumer: FAILED\n");
  return ok ? 0 : 1;
}
