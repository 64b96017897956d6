// Small BAL problems with hand-chosen visibility and an independent dense reference for the SBA kernels:
// the full Jacobian J (2 nnz x (9m + 3n)) by central differences of the projection in long double, and
// everything else (J^T J blocks, gradient, Schur complement, LM step) from J with Eigen in double.
#pragma once

#include <Eigen/Dense>

#include <vector>

#include "hls/sba/camera_model.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"

namespace lmhls::sba::test {

// 6 cameras from the synthetic generator; points with these camera sets (each repeated `copies` times):
// {0,1} {1,2,3} {3,4} {0,2} {4,5} {1,2} and one point seen by all of 0..3. Pairs that share no point:
// (0,4) (0,5) (1,4) (1,5) (2,4) (2,5) (3,5).
inline ba::BalProblem visibility_problem(int copies = 3, double noise = 0.5, unsigned seed = 7) {
  ba::SyntheticOptions so;
  so.cameras = 6;
  so.points = 6;
  so.seed = seed;
  const ba::SyntheticProblem syn = ba::make_synthetic(so);
  const std::vector<std::vector<int>> sets = {{0, 1}, {1, 2, 3}, {3, 4}, {0, 2}, {4, 5}, {1, 2}};
  ba::BalProblem p;
  p.num_cameras = 6;
  p.cameras = syn.initial.cameras;
  std::vector<std::vector<int>> vis;
  for (int c = 0; c < copies; ++c)
    for (const auto& s : sets) vis.push_back(s);
  vis.push_back({0, 1, 2, 3});
  p.num_points = static_cast<int>(vis.size());
  unsigned state = seed;
  auto uni = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24) - 0.5;
  };
  for (int i = 0; i < p.num_points; ++i) {
    double X[3] = {2 * uni(), 2 * uni(), 2 * uni()};
    for (double v : X) p.points.push_back(v);
    // observations in reverse camera order, to exercise the CCS sort
    for (auto it = vis[i].rbegin(); it != vis[i].rend(); ++it) {
      double x[2];
      project_point(&p.cameras[9 * *it], X, x);
      p.obs_camera.push_back(*it);
      p.obs_point.push_back(i);
      p.observations.push_back(x[0] + noise * 4 * uni());
      p.observations.push_back(x[1] + noise * 4 * uni());
    }
  }
  p.num_observations = static_cast<int>(p.obs_camera.size());
  return p;
}

struct DenseReference {
  Eigen::MatrixXd J;      // rows 2o, 2o+1 for CCS observation o; cols 9j.. for camera j, 9m + 3i.. for point i
  Eigen::VectorXd eps;    // x - x^, CCS order
  Eigen::MatrixXd H;      // J^T J
  Eigen::VectorXd g;      // J^T eps
};

// Jacobian of x^ by Richardson-extrapolated central differences in long double (h = 1e-4 relative:
// truncation O(h^4) ~ 1e-16, rounding eps_ld * |x^| / h ~ 1e-19 * 300 / 1e-4 ~ 3e-13 absolute), assembled
// densely.
inline DenseReference dense_reference(const ba::BalProblem& p, const ba::Visibility& v) {
  const int m = v.m, n = v.n, N = 9 * m + 3 * n;
  DenseReference r;
  r.J.setZero(2 * v.nnz, N);
  r.eps.resize(2 * v.nnz);
  for (int o = 0; o < v.nnz; ++o) {
    const int j = v.obs_camera[o], i = v.obs_point[o], f = v.file_obs[o];
    long double cam[9], X[3], x[2];
    for (int k = 0; k < 9; ++k) cam[k] = p.cameras[9 * j + k];
    for (int k = 0; k < 3; ++k) X[k] = p.points[3 * i + k];
    project_point(cam, X, x);
    r.eps[2 * o] = double(p.observations[2 * f] - x[0]);
    r.eps[2 * o + 1] = double(p.observations[2 * f + 1] - x[1]);
    for (int k = 0; k < 12; ++k) {
      long double* par = k < 9 ? &cam[k] : &X[k - 9];
      const long double save = *par;
      const long double h = 1e-4L * (std::fabs(save) > 1 ? std::fabs(save) : 1.0L);
      long double d1[2], d2[2];
      for (int level = 0; level < 2; ++level) {
        const long double hh = level == 0 ? h : h / 2;
        long double xp[2], xm[2];
        *par = save + hh;
        project_point(cam, X, xp);
        *par = save - hh;
        project_point(cam, X, xm);
        *par = save;
        long double* d = level == 0 ? d1 : d2;
        for (int c = 0; c < 2; ++c) d[c] = (xp[c] - xm[c]) / (2 * hh);
      }
      // Richardson: (4 D(h/2) - D(h)) / 3 cancels the h^2 term.
      const int col = k < 9 ? 9 * j + k : 9 * m + 3 * i + (k - 9);
      r.J(2 * o, col) = double((4 * d2[0] - d1[0]) / 3);
      r.J(2 * o + 1, col) = double((4 * d2[1] - d1[1]) / 3);
    }
  }
  r.H = r.J.transpose() * r.J;
  r.g = r.J.transpose() * r.eps;
  return r;
}

// H + damping (Marquardt: mu * clamp(diag H, lo, hi) on the diagonal).
inline Eigen::MatrixXd damped(const Eigen::MatrixXd& H, double mu, double lo = 1e-6, double hi = 1e32) {
  Eigen::MatrixXd Hs = H;
  for (int d = 0; d < H.rows(); ++d) Hs(d, d) += mu * std::min(std::max(H(d, d), lo), hi);
  return Hs;
}

}  // namespace lmhls::sba::test
