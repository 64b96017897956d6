// lmhls ba against Ceres Solver on the same BAL problems, in the same process and run.
//
// Ceres: the BAL reprojection residual (written here like Ceres's examples/snavely_reprojection_error.h:
// angle-axis rotation, BAL projection and distortion, residual = predicted - observed) with automatic
// derivatives, points eliminated first (Schur ordering), one thread, DENSE_SCHUR and SPARSE_SCHUR, the
// default trust-region LM. lmhls: bundle_adjust() with the dense and the sparse reduced solver. Same
// iteration limit for all. Time per iteration excludes set-up on both sides (Ceres: minimizer time /
// steps; lmhls: run time minus layout set-up / steps). Prints one table row per problem.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "host/ba/bal_problem.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/common/errors.hpp"

namespace {

struct BalResidual {
  BalResidual(double x, double y) : x_(x), y_(y) {}
  template <class T>
  bool operator()(const T* cam, const T* X, T* r) const {
    T P[3];
    ceres::AngleAxisRotatePoint(cam, X, P);
    for (int k = 0; k < 3; ++k) P[k] += cam[3 + k];
    const T px = -P[0] / P[2], py = -P[1] / P[2];
    const T rho = px * px + py * py;
    const T d = T(1) + rho * (cam[7] + cam[8] * rho);
    r[0] = cam[6] * d * px - x_;
    r[1] = cam[6] * d * py - y_;
    return true;
  }
  double x_, y_;
};

struct Row {
  double initial = 0, final_cost = 0, per_it = 0, total = 0;
  int iterations = 0;
  std::string status;
};

Row run_ceres(const lmhls::ba::BalProblem& p, ceres::LinearSolverType type, int max_iterations) {
  std::vector<double> cams = p.cameras, pts = p.points;
  ceres::Problem problem;
  for (int o = 0; o < p.num_observations; ++o) {
    auto* cost = new ceres::AutoDiffCostFunction<BalResidual, 2, 9, 3>(
        new BalResidual(p.observations[2 * o], p.observations[2 * o + 1]));
    problem.AddResidualBlock(cost, nullptr, &cams[9 * p.obs_camera[o]], &pts[3 * p.obs_point[o]]);
  }
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (int i = 0; i < p.num_points; ++i) ordering->AddElementToGroup(&pts[3 * i], 0);
  for (int j = 0; j < p.num_cameras; ++j) ordering->AddElementToGroup(&cams[9 * j], 1);
  ceres::Solver::Options opt;
  opt.linear_solver_type = type;
  opt.linear_solver_ordering.reset(ordering);
  opt.num_threads = 1;
  opt.max_num_iterations = max_iterations;
  opt.minimizer_progress_to_stdout = false;
  opt.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(opt, &problem, &s);
  Row r;
  r.initial = s.initial_cost;
  r.final_cost = s.final_cost;
  r.iterations = s.num_successful_steps + s.num_unsuccessful_steps;
  r.per_it = r.iterations > 0 ? s.minimizer_time_in_seconds / r.iterations : 0;
  r.total = s.total_time_in_seconds;
  r.status = s.termination_type == ceres::CONVERGENCE ? "converged" : ceres::TerminationTypeToString(s.termination_type);
  return r;
}

Row run_lmhls(const lmhls::ba::BalProblem& p, lmhls::ba::SolverKind kind, int max_iterations) {
  lmhls::ba::BaOptions o;
  o.solver = kind;
  o.max_iterations = max_iterations;
  const auto res = lmhls::ba::bundle_adjust(p, o);
  Row r;
  r.initial = res.initial_cost;
  r.final_cost = res.final_cost;
  r.iterations = res.iterations;
  r.per_it = res.iterations > 0 ? (res.time_s - res.setup_time_s) / res.iterations : 0;
  r.total = res.time_s;
  r.status = res.status;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int max_iterations = 50;
  bool skip_dense_above = false;
  int dense_limit = 0;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--max-iterations" && a + 1 < argc) {
      max_iterations = std::atoi(argv[++a]);
    } else if (s == "--dense-max-cameras" && a + 1 < argc) {
      skip_dense_above = true;
      dense_limit = std::atoi(argv[++a]);
    } else {
      files.push_back(s);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: lmhls_ba_vs_ceres [--max-iterations N] [--dense-max-cameras M] PROBLEM.bal...\n");
    return 2;
  }
  std::printf("%-28s %5s %6s %7s | %12s %12s %12s %12s %8s | %5s %5s %5s %5s | %9s %9s %9s %9s | %6s\n", "problem",
              "m", "n", "nnz", "initial", "ceres_dense", "ceres_sparse", "lmhls", "dcost%", "itCD", "itCS", "itLD",
              "itLS", "s/it_CD", "s/it_CS", "s/it_LD", "s/it_LS", "ratio");
  for (const std::string& f : files) {
    lmhls::ba::BalProblem p;
    try {
      p = lmhls::ba::read_bal(f);
    } catch (const lmhls::UserError& e) {
      std::fprintf(stderr, "lmhls_ba_vs_ceres: %s\n", e.what());
      return 1;
    }
    const bool dense = !skip_dense_above || p.num_cameras <= dense_limit;
    Row cd, ld;
    if (dense) {
      cd = run_ceres(p, ceres::DENSE_SCHUR, max_iterations);
      ld = run_lmhls(p, lmhls::ba::SolverKind::kDense, max_iterations);
    }
    const Row cs = run_ceres(p, ceres::SPARSE_SCHUR, max_iterations);
    const Row ls = run_lmhls(p, lmhls::ba::SolverKind::kSparse, max_iterations);
    const double ceres_best = dense ? std::min(cd.per_it, cs.per_it) : cs.per_it;
    const double lmhls_best = dense ? std::min(ld.per_it, ls.per_it) : ls.per_it;
    const double ceres_cost = dense ? std::min(cd.final_cost, cs.final_cost) : cs.final_cost;
    const double lmhls_cost = dense ? std::min(ld.final_cost, ls.final_cost) : ls.final_cost;
    std::string name = f.substr(f.find_last_of('/') + 1);
    if (name.size() > 28) name = name.substr(name.size() - 28);
    auto num = [&](double v, bool have) {
      static char buf[8][32];
      static int k = 0;
      k = (k + 1) % 8;
      if (have)
        std::snprintf(buf[k], sizeof buf[k], "%.6e", v);
      else
        std::snprintf(buf[k], sizeof buf[k], "-");
      return buf[k];
    };
    std::printf("%-28s %5d %6d %7d | %12.6e %12s %12.6e %12.6e %+8.4f | %5s %5d %5s %5d | %9s %9.4f %9s %9.4f | %6.3f\n",
                name.c_str(), p.num_cameras, p.num_points, p.num_observations, cs.initial, num(cd.final_cost, dense),
                cs.final_cost, lmhls_cost, 100.0 * (lmhls_cost - ceres_cost) / ceres_cost,
                dense ? std::to_string(cd.iterations).c_str() : "-", cs.iterations,
                dense ? std::to_string(ld.iterations).c_str() : "-", ls.iterations,
                dense ? std::to_string(cd.per_it).substr(0, 9).c_str() : "-", cs.per_it,
                dense ? std::to_string(ld.per_it).substr(0, 9).c_str() : "-", ls.per_it, lmhls_best / ceres_best);
    std::fflush(stdout);
  }
  return 0;
}
