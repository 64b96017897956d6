// One solver on one BAL problem per process, so that peak memory (getrusage ru_maxrss, the process's peak
// resident set) is measured the same way for Ceres and for lmhls: scripts/bench_ba.sh runs each solver in
// its own process, side by side, and prints the table.
//
// Ceres: the BAL reprojection residual (written here like Ceres's examples/snavely_reprojection_error.h:
// angle-axis rotation, BAL projection and distortion, residual = predicted - observed) with automatic
// derivatives, points eliminated first (Schur ordering), one thread, the default trust-region LM, with
// SPARSE_SCHUR (SuiteSparse), ITERATIVE_SCHUR + SCHUR_JACOBI, or DENSE_SCHUR. lmhls: bundle_adjust() with
// the dense, sparse (CHOLMOD), pcg or auto reduced solver. Same iteration limit for all. Time per iteration
// excludes set-up on both sides (Ceres: minimizer time / steps; lmhls: run time minus layout set-up /
// steps). Output: one line of key=value pairs.
//
// --one-camera: the problem as taken by one camera (a video, a rig calibrated as one, COLMAP's
// ImageReader.single_camera): every image gets camera 0's f, k1 and k2, and they are one set for all, a
// parameter block of its own in Ceres (beside one 6-parameter pose block per image) and one set of free
// parameters in lmhls (BaOptions::free, the map of the COLMAP path).
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <sys/resource.h>

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "host/ba/bal_problem.hpp"
#include "host/ba/ba_report.hpp"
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

// The BAL residual with the pose (angle-axis, translation) and the intrinsics (f, k1, k2) as two blocks.
struct SharedIntrinsicsResidual {
  SharedIntrinsicsResidual(double x, double y) : bal(x, y) {}
  template <class T>
  bool operator()(const T* pose, const T* intrinsics, const T* X, T* r) const {
    T cam[9];
    for (int k = 0; k < 6; ++k) cam[k] = pose[k];
    for (int k = 0; k < 3; ++k) cam[6 + k] = intrinsics[k];
    return bal(cam, X, r);
  }
  BalResidual bal;
};

// Camera 0's intrinsics for every image (the start of a one-camera adjustment), in place.
void to_one_camera(lmhls::ba::BalProblem& p) {
  for (int j = 1; j < p.num_cameras; ++j)
    for (int k = 6; k < 9; ++k) p.cameras[9 * j + k] = p.cameras[k];
}

// Free parameters of one camera: f, k1, k2 (0, 1, 2) shared, each image's pose its own.
lmhls::ba::FreeParameters one_camera_map(int cameras) {
  lmhls::ba::FreeParameters f;
  f.count = 3;
  for (int j = 0; j < cameras; ++j) {
    for (int k = 0; k < 6; ++k) f.index.push_back(f.count++);
    f.index.insert(f.index.end(), {0, 1, 2});
  }
  return f;
}

struct Row {
  double initial = 0, final_cost = 0, per_it = 0, total = 0, stile_hw_ms = -1;
  int iterations = 0;
  long linear_iterations = 0;
  std::string status, solver;
};

Row run_ceres(const lmhls::ba::BalProblem& p, ceres::LinearSolverType type, int max_iterations, int threads,
              bool progress, bool one_camera) {
  // The problem keeps its own copies of the parameters; p is released by the caller only after the run.
  std::vector<double> cams = p.cameras, pts = p.points, poses, intrinsics(p.cameras.begin() + 6, p.cameras.begin() + 9);
  for (int j = 0; one_camera && j < p.num_cameras; ++j)
    poses.insert(poses.end(), p.cameras.begin() + 9 * j, p.cameras.begin() + 9 * j + 6);
  ceres::Problem problem;
  for (int o = 0; o < p.num_observations; ++o) {
    const double x = p.observations[2 * o], y = p.observations[2 * o + 1];
    double* X = &pts[3 * p.obs_point[o]];
    if (one_camera)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SharedIntrinsicsResidual, 2, 6, 3, 3>(
                                   new SharedIntrinsicsResidual(x, y)),
                               nullptr, &poses[6 * p.obs_camera[o]], intrinsics.data(), X);
    else
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BalResidual, 2, 9, 3>(new BalResidual(x, y)), nullptr,
                               &cams[9 * p.obs_camera[o]], X);
  }
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (int i = 0; i < p.num_points; ++i) ordering->AddElementToGroup(&pts[3 * i], 0);
  for (int j = 0; j < p.num_cameras; ++j) ordering->AddElementToGroup(one_camera ? &poses[6 * j] : &cams[9 * j], 1);
  if (one_camera) ordering->AddElementToGroup(intrinsics.data(), 1);
  ceres::Solver::Options opt;
  opt.linear_solver_type = type;
  if (type == ceres::ITERATIVE_SCHUR) opt.preconditioner_type = ceres::SCHUR_JACOBI;
  opt.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  opt.linear_solver_ordering.reset(ordering);
  opt.num_threads = threads;
  opt.max_num_iterations = max_iterations;
  // --progress: Ceres's per-iteration table (cost, |gradient|, radius, CG iterations) on stdout, to set
  // beside lmhls ba's own log; the summary line stays the last line.
  opt.minimizer_progress_to_stdout = progress;
  opt.logging_type = progress ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(opt, &problem, &s);
  Row r;
  r.initial = s.initial_cost;
  r.final_cost = s.final_cost;
  // Ceres's summary.iterations starts with iteration 0 (the initial evaluation, counted as a successful
  // step); the LM steps are the rest, as lmhls counts them.
  r.iterations = static_cast<int>(s.iterations.size()) - 1;
  r.per_it = r.iterations > 0 ? s.minimizer_time_in_seconds / r.iterations : 0;
  r.total = s.total_time_in_seconds;
  r.status = s.termination_type == ceres::CONVERGENCE ? "converged" : ceres::TerminationTypeToString(s.termination_type);
  r.linear_iterations = 0;
  for (const auto& it : s.iterations) r.linear_iterations += it.linear_solver_iterations;
  return r;
}

Row run_lmhls(const lmhls::ba::BalProblem& p, lmhls::ba::SolverKind kind, int max_iterations, int threads,
              bool progress, bool one_camera) {
  lmhls::ba::BaOptions o;
  if (one_camera) o.free = one_camera_map(p.num_cameras);
  o.solver = kind;
  o.max_iterations = max_iterations;
  o.threads = threads;
  const auto res = lmhls::ba::bundle_adjust(p, o);
  Row r;
  r.initial = res.initial_cost;
  r.final_cost = res.final_cost;
  r.iterations = res.iterations;
  r.per_it = res.iterations > 0 ? (res.time_s - res.setup_time_s) / res.iterations : 0;
  r.total = res.time_s;
  r.status = lmhls::ba::status_name(res.status);
  r.solver = res.solver;
  r.linear_iterations = res.linear_iterations;
  if (progress)
    for (const auto& it : res.log)
      std::printf("%4d %.9e %+.3e rho %+.3e radius %.3e cg %d%s\n", it.iteration, it.cost, it.cost_change, it.rho,
                  it.radius, it.linear_iterations, it.accepted ? "" : " rejected");
  // Modeled hardware ms per iteration of the S-tile step, the one step of the iteration that has shipped
  // tops, on the KC705-fitting engine, when the modeled design fits the part (model_fits_part: DSP and
  // every step's on-chip buffers); otherwise no figure (printed negative, shown "-"). The other steps have
  // no top yet, and a time for hardware that does not exist or does not fit is not a result.
  if (lmhls::ba::model_fits_part(res)) r.stile_hw_ms = res.part_engine_cycles / (res.clock_mhz * 1e3);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int max_iterations = 50, threads = 1;
  bool progress = false, one_camera = false;
  std::string solver, file;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--max-iterations" && a + 1 < argc)
      max_iterations = std::atoi(argv[++a]);
    else if (s == "--progress")
      progress = true;
    else if (s == "--one-camera")
      one_camera = true;
    else if (s == "--threads" && a + 1 < argc)
      threads = std::max(1, std::atoi(argv[++a]));
    else if (s == "--solver" && a + 1 < argc)
      solver = argv[++a];
    else
      file = s;
  }
  const bool ceres_side = solver.rfind("ceres-", 0) == 0, lmhls_side = solver.rfind("lmhls-", 0) == 0;
  if (file.empty() || (!ceres_side && !lmhls_side)) {
    std::fprintf(stderr,
                 "usage: lmhls_ba_vs_ceres --solver ceres-sparse|ceres-iterative|ceres-dense|lmhls-dense|"
                 "lmhls-sparse|lmhls-pcg|lmhls-matrix-free|lmhls-auto [--max-iterations N] [--threads N] [--progress] [--one-camera] "
                 "PROBLEM.bal\n");
    return 2;
  }
  try {
    lmhls::ba::BalProblem p = lmhls::ba::read_bal(file);
    if (one_camera) to_one_camera(p);
    Row r;
    if (solver == "ceres-sparse")
      r = run_ceres(p, ceres::SPARSE_SCHUR, max_iterations, threads, progress, one_camera);
    else if (solver == "ceres-iterative")
      r = run_ceres(p, ceres::ITERATIVE_SCHUR, max_iterations, threads, progress, one_camera);
    else if (solver == "ceres-dense")
      r = run_ceres(p, ceres::DENSE_SCHUR, max_iterations, threads, progress, one_camera);
    else
      r = run_lmhls(p, lmhls::ba::parse_solver(solver.substr(6)), max_iterations, threads, progress, one_camera);
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("solver=%s used=%s m=%d n=%d nnz=%d initial=%.9e final=%.9e iterations=%d linear=%ld "
                "s_per_it=%.6f peak_rss_mb=%.1f stile_hw_ms=%.3f status=%s\n",
                solver.c_str(), r.solver.empty() ? solver.c_str() : r.solver.c_str(), p.num_cameras, p.num_points,
                p.num_observations, r.initial, r.final_cost, r.iterations, r.linear_iterations, r.per_it,
                ru.ru_maxrss / 1024.0, r.stile_hw_ms, r.status.c_str());
  } catch (const lmhls::UserError& e) {
    std::fprintf(stderr, "lmhls_ba_vs_ceres: %s\n", e.what());
    return 1;
  }
  return 0;
}
