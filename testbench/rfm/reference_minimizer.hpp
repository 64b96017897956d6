// An independent reference minimiser of the RFM objective (symmetric epipolar or Sampson distance) for the tests: Eigen's MINPACK-style
// Levenberg–Marquardt (unsupported/NonLinearOptimization) with numerical differentiation, over the nine
// entries of G in F = T2^T rank2(G) T1 (own centroid/scale conditioning), residuals computed directly in
// pixels from the definition. It shares no code with the kernel.
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include <vector>

#include "host/rfm/refine.hpp"

namespace lmhls::test {

struct ReferenceFit {
  Eigen::Matrix3d F;
  double rms_px;
};

inline Eigen::Matrix3d rank2(const Eigen::Matrix3d& G) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(G, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = svd.singularValues();
  s(2) = 0;
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

inline double symmetric_distance_sq(const Eigen::Matrix3d& F, const Match& m) {
  const Eigen::Vector3d a(m.x1, m.y1, 1), b(m.x2, m.y2, 1);
  const Eigen::Vector3d l2 = F * a, l1 = F.transpose() * b;
  const double r = b.dot(l2);
  return r * r * (1 / l1.head<2>().squaredNorm() + 1 / l2.head<2>().squaredNorm());
}

// Sampson distance squared, r^2 / (|l1_xy|^2 + |l2_xy|^2) (Hartley & Zisserman eq. 11.9), pixels.
inline double sampson_distance_sq(const Eigen::Matrix3d& F, const Match& m) {
  const Eigen::Vector3d a(m.x1, m.y1, 1), b(m.x2, m.y2, 1);
  const Eigen::Vector3d l2 = F * a, l1 = F.transpose() * b;
  const double r = b.dot(l2);
  return r * r / (l1.head<2>().squaredNorm() + l2.head<2>().squaredNorm());
}

inline double distance_sq(bool sampson, const Eigen::Matrix3d& F, const Match& m) {
  return sampson ? sampson_distance_sq(F, m) : symmetric_distance_sq(F, m);
}

inline ReferenceFit reference_minimize(const std::vector<Match>& matches, const Eigen::Matrix3d& F0,
                                       bool sampson = false) {
  auto conditioning = [&](bool second) {
    double cx = 0, cy = 0, d = 0;
    for (const Match& m : matches) {
      cx += second ? m.x2 : m.x1;
      cy += second ? m.y2 : m.y1;
    }
    cx /= matches.size();
    cy /= matches.size();
    for (const Match& m : matches) d += std::hypot((second ? m.x2 : m.x1) - cx, (second ? m.y2 : m.y1) - cy);
    const double s = matches.size() / d;
    Eigen::Matrix3d T;
    T << s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1;
    return T;
  };
  const Eigen::Matrix3d T1 = conditioning(false), T2 = conditioning(true);
  struct Functor {
    using Scalar = double;
    enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
    using InputType = Eigen::VectorXd;
    using ValueType = Eigen::VectorXd;
    using JacobianType = Eigen::MatrixXd;
    const std::vector<Match>* m;
    Eigen::Matrix3d T1, T2;
    bool sampson;
    int inputs() const { return 9; }
    int values() const { return static_cast<int>(m->size()); }
    Eigen::Matrix3d F_of(const Eigen::VectorXd& x) const {
      Eigen::Matrix3d G;
      G << x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), x(8);
      return T2.transpose() * rank2(G / G.norm()) * T1;
    }
    int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
      const Eigen::Matrix3d F = F_of(x);
      for (int i = 0; i < values(); ++i) f(i) = std::sqrt(distance_sq(sampson, F, (*m)[static_cast<std::size_t>(i)]));
      return 0;
    }
  };
  Functor fn{&matches, T1, T2, sampson};
  const Eigen::Matrix3d G0 = T2.inverse().transpose() * F0 * T1.inverse();
  Eigen::VectorXd x(9);
  for (int k = 0; k < 9; ++k) x(k) = G0(k / 3, k % 3) / G0.norm();
  Eigen::NumericalDiff<Functor> numeric(fn);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Functor>> lm(numeric);
  lm.parameters.maxfev = 20000;
  lm.parameters.xtol = 1e-14;
  lm.parameters.ftol = 1e-14;
  lm.minimize(x);
  ReferenceFit fit;
  fit.F = fn.F_of(x);
  double s = 0;
  for (const Match& m : matches) s += distance_sq(sampson, fit.F, m);
  fit.rms_px = std::sqrt(s / matches.size());
  return fit;
}

}  // namespace lmhls::test
