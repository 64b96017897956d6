// The RFM refinement solved two ways in the same run, on the same data and the same objective:
//   lmhls: the C-simulated kernel through the host wrapper (refine_fundamental), stream and seed;
//   Ceres: the orthonormal representation F = R(q_u) diag(1, s, 0) R(q_v)^T (two unit quaternions with
//          Ceres's quaternion manifold, and s), the same pixel-weighted symmetric epipolar residual in
//          Hartley-normalised coordinates, automatic differentiation, LEVENBERG_MARQUARDT + DENSE_QR,
//          one thread.
// Prints final RMS (px), iterations and the median wall time of each over repetitions, and the ratios.
//   rfm_vs_ceres [--repetitions N]
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "host/rfm/hartley_normalization.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

struct EpipolarCost {
  double x1, y1, x2, y2, w1, w2;
  template <class T>
  bool operator()(const T* qu, const T* qv, const T* s, T* residual) const {
    T U[9], V[9];
    ceres::QuaternionToRotation(qu, U);  // row-major
    ceres::QuaternionToRotation(qv, V);
    T F[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) F[3 * r + c] = U[3 * r] * V[3 * c] + s[0] * U[3 * r + 1] * V[3 * c + 1];
    const T l2x = F[0] * x1 + F[1] * y1 + F[2], l2y = F[3] * x1 + F[4] * y1 + F[5], l2z = F[6] * x1 + F[7] * y1 + F[8];
    const T l1x = F[0] * x2 + F[3] * y2 + F[6], l1y = F[1] * x2 + F[4] * y2 + F[7];
    const T r = x2 * l2x + y2 * l2y + l2z;
    residual[0] = r * ceres::sqrt(w1 / (l1x * l1x + l1y * l1y) + w2 / (l2x * l2x + l2y * l2y));
    return true;
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void rotation_to_quaternion(const Eigen::Matrix3d& R, double q[4]) {
  double Rm[9];
  for (int k = 0; k < 9; ++k) Rm[k] = R(k / 3, k % 3);
  ceres::RotationMatrixToQuaternion(ceres::RowMajorAdapter3x3(static_cast<const double*>(Rm)), q);
}

struct CeresRun {
  double rms_px, seconds;
  int iterations;
};

CeresRun solve_with_ceres(const std::vector<lmhls::Match>& matches, const Eigen::Matrix3d& F0) {
  const lmhls::Normalization norm = lmhls::hartley_normalize(matches);
  const Eigen::Matrix3d Fn = lmhls::normalize_fundamental(F0, norm);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Fn, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0) U.col(2) *= -1;  // rotations; the third columns do not enter F
  if (V.determinant() < 0) V.col(2) *= -1;
  double qu[4], qv[4], s = svd.singularValues()(1) / svd.singularValues()(0);
  rotation_to_quaternion(U, qu);
  rotation_to_quaternion(V, qv);
  const double w1 = 1 / (norm.scale1 * norm.scale1), w2 = 1 / (norm.scale2 * norm.scale2);

  const auto t0 = std::chrono::steady_clock::now();
  ceres::Problem problem;
  for (const lmhls::Match& m : norm.normalized)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EpipolarCost, 1, 4, 4, 1>(
                                 new EpipolarCost{m.x1, m.y1, m.x2, m.y2, w1, w2}),
                             nullptr, qu, qv, &s);
  problem.SetManifold(qu, new ceres::QuaternionManifold);
  problem.SetManifold(qv, new ceres::QuaternionManifold);
  ceres::Solver::Options options;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.max_num_iterations = 200;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {std::sqrt(2 * summary.final_cost / double(matches.size())), seconds,
          static_cast<int>(summary.iterations.size())};
}

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 21;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--repetitions") == 0) repetitions = std::max(1, std::atoi(argv[i + 1]));
  std::printf("%-7s %-16s %10s %6s %12s %9s\n", "matches", "solver", "rms_px", "iters", "median_ms", "vs_ceres");
  for (int n : {20, 96, 573}) {
    lmhls::TwoViewSpec spec;
    spec.matches = n;
    spec.seed = static_cast<std::uint64_t>(n);
    const lmhls::TwoView tv = lmhls::make_two_view(spec);
    const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
    std::vector<double> ceres_times;
    CeresRun ceres_run{};
    for (int r = 0; r < repetitions; ++r) {
      ceres_run = solve_with_ceres(tv.noisy, F0);
      ceres_times.push_back(ceres_run.seconds);
    }
    const double ceres_ms = 1e3 * median(ceres_times);
    std::printf("%-7d %-16s %10.5f %6d %12.4f %9s\n", n, "ceres", ceres_run.rms_px, ceres_run.iterations, ceres_ms, "1.00x");
    for (auto arch : {lmhls::RfmArch::kStream, lmhls::RfmArch::kSeed})
      for (auto prec : {lmhls::Precision::kDouble, lmhls::Precision::kFloat}) {
        lmhls::RefineOptions o;
        o.arch = arch;
        o.precision = prec;
        std::vector<double> times;
        lmhls::RefineResult result;
        for (int r = 0; r < repetitions; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          result = lmhls::refine_fundamental(tv.noisy, F0, o);
          times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        const double ms = 1e3 * median(times);
        const std::string name = "lmhls " + result.arch + "/" + result.precision;
        std::printf("%-7d %-16s %10.5f %6d %12.4f %8.1fx\n", n, name.c_str(), result.rms_final_px, result.iterations, ms,
                    ceres_ms / ms);
      }
  }
  std::printf("vs_ceres = Ceres median time / lmhls median time (same process, same data, same objective).\n");
  return 0;
}
