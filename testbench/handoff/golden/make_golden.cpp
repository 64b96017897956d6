// lmhls_handoff_golden: writes the golden data of the hand-off testbenches, data/golden/<top>/.
//
//   lmhls_handoff_golden SHIPPED_TOPS_LIST OUTPUT_DIR      (scripts/make_handoff_golden.sh runs it)
//
// For every top of the list it writes input.txt and expected.txt (format: testbench/handoff/
// handoff_common.hpp). The references are independent of the kernels:
//  * rfm: a deterministic synthetic two-view problem (random non-planar scene, two cameras, 0.5 px
//    Gaussian noise), Hartley-normalised, a normalised 8-point start (Eigen JacobiSVD), and the minimum of
//    the same weighted symmetric-epipolar objective over rank-2 F found by Eigen's MINPACK
//    Levenberg-Marquardt with central differences, in double;
//  * sba: a small visibility pattern with random blocks, U damped exactly, and S tiles summed in long double;
//  * sba vinv: random positive semidefinite 3x3 blocks, damped exactly, the inverses by Gauss-Jordan in long double;
//  * sba yblocks: random W blocks and V*^-1 of random points, Y in long double;
//  * sba jacobian: a small scene (cameras, points, noisy measurements), each observation's weighted error
//    and Jacobian blocks by forward-mode derivatives (Eigen AutoDiffScalar) of a Rodrigues projection in long
//    double;
//  * sba erhs: a small camera layout with random blocks and e from sums in long double;
//  * sba backsub: a small point layout with random blocks and delta_b from sums in long double;
//  * sba pcg: a camera sequence's reduced system S (random Jacobian blocks, exact in float) and the solution of
//    S x = e by Cholesky in long double.
// Inputs are rounded to float before anything is computed, so float and double tops see the same problem.
#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

double to_float(double v) { return static_cast<double>(static_cast<float>(v)); }

class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), out_(path) {}
  bool ok() const { return static_cast<bool>(out_); }
  void comment(const std::string& c) { out_ << "# " << c << "\n"; }
  // %.17g: every double (so every float too) reads back exactly with operator>> / strtod.
  void entry(const std::string& name, const std::vector<double>& v, int per_line = 6) {
    out_ << name << " " << v.size();
    for (std::size_t k = 0; k < v.size(); ++k) {
      out_ << ((k % per_line == 0) ? "\n  " : " ");
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v[k]);
      out_ << buf;
    }
    out_ << "\n";
  }
  void scalar(const std::string& name, double v) { entry(name, {v}); }
  bool close() {
    out_.close();
    if (!out_) std::cerr << "lmhls_handoff_golden: cannot write " << path_ << "\n";
    return static_cast<bool>(out_);
  }

 private:
  std::string path_;
  std::ofstream out_;
};

// ---------------------------------------------------------------- rfm
struct RfmProblem {
  std::vector<double> matches;  // normalised x1 y1 x2 y2, float-representable
  double w1 = 1, w2 = 1;
  Eigen::Matrix3d F0;
};

Eigen::Matrix3d rank2(const Eigen::Matrix3d& X) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(X, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = svd.singularValues();
  s(2) = 0;
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

Eigen::Matrix3d canonical(Eigen::Matrix3d F) {
  F /= F.norm();
  Eigen::Index r, c;
  F.cwiseAbs().maxCoeff(&r, &c);
  return F(r, c) < 0 ? Eigen::Matrix3d(-F) : F;
}

double residual(const Eigen::Matrix3d& F, const double* m, double w1, double w2) {
  const Eigen::Vector3d a(m[0], m[1], 1), b(m[2], m[3], 1);
  const Eigen::Vector3d l2 = F * a, l1 = F.transpose() * b;
  const double r = b.dot(l2);
  return r * std::sqrt(w1 / (l1(0) * l1(0) + l1(1) * l1(1)) + w2 / (l2(0) * l2(0) + l2(1) * l2(1)));
}

struct RfmFunctor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  const RfmProblem* p;
  int inputs() const { return 9; }
  int values() const { return static_cast<int>(p->matches.size() / 4); }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    Eigen::Matrix3d X;
    X << x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), x(8);
    const Eigen::Matrix3d F = rank2(X);
    for (int i = 0; i < values(); ++i) f(i) = residual(F, &p->matches[static_cast<std::size_t>(4 * i)], p->w1, p->w2);
    return 0;
  }
};

double rfm_cost(const Eigen::Matrix3d& F, const RfmProblem& p) {
  double c = 0;
  for (std::size_t i = 0; i < p.matches.size() / 4; ++i) {
    const double f = residual(F, &p.matches[4 * i], p.w1, p.w2);
    c += f * f;
  }
  return c;
}

RfmProblem make_rfm_problem(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-2.0, 2.0), uy(-1.5, 1.5), uz(4.0, 8.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  Eigen::Matrix3d K;
  K << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Vector3d t(-1.0, 0.1, 0.2);
  std::vector<Eigen::Vector4d> px;
  while (static_cast<int>(px.size()) < n) {
    const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng));
    const Eigen::Vector3d a = K * X, b = K * (R * X + t);
    if (b(2) <= 0.5) continue;
    px.emplace_back(a(0) / a(2) + noise(rng), a(1) / a(2) + noise(rng), b(0) / b(2) + noise(rng),
                    b(1) / b(2) + noise(rng));
  }
  // Hartley normalisation per image: centroid to the origin, mean distance sqrt(2).
  RfmProblem p;
  double scale[2], cx[2], cy[2];
  for (int im = 0; im < 2; ++im) {
    cx[im] = cy[im] = 0;
    for (const auto& q : px) {
      cx[im] += q(2 * im);
      cy[im] += q(2 * im + 1);
    }
    cx[im] /= n;
    cy[im] /= n;
    double d = 0;
    for (const auto& q : px) d += std::hypot(q(2 * im) - cx[im], q(2 * im + 1) - cy[im]);
    scale[im] = std::sqrt(2.0) * n / d;
  }
  for (const auto& q : px)
    for (int im = 0; im < 2; ++im) {
      p.matches.push_back(to_float((q(2 * im) - cx[im]) * scale[im]));
      p.matches.push_back(to_float((q(2 * im + 1) - cy[im]) * scale[im]));
    }
  p.w1 = to_float(1.0 / (scale[0] * scale[0]));
  p.w2 = to_float(1.0 / (scale[1] * scale[1]));
  // Normalised 8-point estimate: least-squares null vector of the epipolar constraints, then rank 2.
  Eigen::MatrixXd A(n, 9);
  for (int i = 0; i < n; ++i) {
    const double* m = &p.matches[static_cast<std::size_t>(4 * i)];
    A.row(i) << m[2] * m[0], m[2] * m[1], m[2], m[3] * m[0], m[3] * m[1], m[3], m[0], m[1], 1;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd f = svd.matrixV().col(8);
  Eigen::Matrix3d F;
  F << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
  F = canonical(rank2(F));
  for (int k = 0; k < 9; ++k) F(k / 3, k % 3) = to_float(F(k / 3, k % 3));
  p.F0 = F;
  return p;
}

bool write_rfm(const std::string& dir, const std::string& top) {
  const int n = 96;  // the seed's middle experiment size
  const RfmProblem p = make_rfm_problem(n, 20261214u);
  RfmFunctor fun{&p};
  Eigen::NumericalDiff<RfmFunctor, Eigen::Central> diff(fun);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<RfmFunctor, Eigen::Central>> lm(diff);
  lm.parameters.ftol = 1e-15;
  lm.parameters.xtol = 1e-15;
  lm.parameters.maxfev = 200000;
  Eigen::VectorXd x(9);
  for (int k = 0; k < 9; ++k) x(k) = p.F0(k / 3, k % 3);
  const int info = lm.minimize(x);
  Eigen::Matrix3d X;
  X << x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), x(8);
  const Eigen::Matrix3d F = canonical(rank2(X));
  // f_init is rank 2 only up to its rounding to float; both architectures evaluate rank-2 F (the seed's
  // SVD correction, the stream's U diag(1, s, 0) V^T), so the initial cost is that of its rank-2 projection.
  const double c0 = rfm_cost(rank2(p.F0), p), c1 = rfm_cost(F, p);
  std::cerr << top << ": reference LM info " << info << ", " << lm.nfev << " evaluations, cost " << c0 << " -> "
            << c1 << "\n";
  if (!(c1 < c0)) return false;

  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Synthetic two-view problem, " + std::to_string(n) +
             " matches,");
  in.comment("0.5 px noise, Hartley-normalised (x1 y1 x2 y2 per match), normalised 8-point start f_init.");
  in.entry("matches", p.matches, 4);
  std::vector<double> f0(9);
  for (int k = 0; k < 9; ++k) f0[static_cast<std::size_t>(k)] = p.F0(k / 3, k % 3);
  in.entry("f_init", f0, 3);
  in.entry("weights", {p.w1, p.w2});
  in.scalar("residual", 0);  // symmetric epipolar distance
  in.scalar("solver", 0);    // LDL^T
  in.scalar("loss", 0);      // plain least squares
  in.scalar("loss_scale", 1);
  in.scalar("tau", to_float(1e-3));
  in.scalar("epsilon", to_float(1e-8));
  in.scalar("max_iterations", 200);
  in.scalar("fd_relative_step", 0);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": cost_initial = cost at rank2(f_init); f_ref, cost_ref = minimum of");
  out.comment("the same objective over rank-2 F (Eigen MINPACK LM, central differences, double).");
  out.scalar("cost_initial", c0);
  std::vector<double> fr(9);
  for (int k = 0; k < 9; ++k) fr[static_cast<std::size_t>(k)] = F(k / 3, k % 3);
  out.entry("f_ref", fr, 3);
  out.scalar("cost_ref", c1);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba
bool write_sba(const std::string& dir, const std::string& top) {
  const int m = 6, np = 40;
  std::mt19937 rng(5u);
  // Block values k / 1024, |k| <= 1024: exact in float and short in decimal. Products need 20 fraction
  // bits and tile sums a few integer bits, more than float's 24: the float top rounds, the double one
  // (53 bits) does not, and the long-double reference is exact.
  std::uniform_int_distribution<int> kint(-1024, 1024);
  auto uni = [&](std::mt19937&) { return kint(rng) / 1024.0; };
  std::bernoulli_distribution seen(0.45);
  // Visibility: cameras 0 and 5 never share a point (their tile must not exist); points 0..5 are seen by
  // exactly two cameras; every point by at least two.
  std::vector<std::set<int>> cams_of(np);
  for (int i = 0; i < np; ++i) {
    if (i < 6) {
      cams_of[static_cast<std::size_t>(i)] = {i % 5, i % 5 + 1};
      continue;
    }
    auto& s = cams_of[static_cast<std::size_t>(i)];
    while (s.size() < 2) {
      s.clear();
      for (int j = 0; j < m; ++j)
        if (seen(rng)) s.insert(j);
      if (s.count(0) && s.count(5)) s.erase(5);
    }
  }
  // CCS order: per camera, its points ascending.
  std::map<std::pair<int, int>, int> obs;  // (point, camera) -> observation index
  int nobs = 0;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < np; ++i)
      if (cams_of[static_cast<std::size_t>(i)].count(j)) obs[{i, j}] = nobs++;
  std::vector<double> pair_cam, pair_ptr{0}, term_y, term_w;
  for (int j = 0; j < m; ++j)
    for (int k = j; k < m; ++k) {
      std::vector<int> common;
      for (int i = 0; i < np; ++i)
        if (cams_of[static_cast<std::size_t>(i)].count(j) && cams_of[static_cast<std::size_t>(i)].count(k))
          common.push_back(i);
      if (common.empty()) continue;
      pair_cam.push_back(j);
      pair_cam.push_back(k);
      for (int i : common) {
        term_y.push_back(obs[{i, j}]);
        term_w.push_back(obs[{i, k}]);
      }
      pair_ptr.push_back(static_cast<double>(term_y.size()));
    }
  const int num_pairs = static_cast<int>(pair_cam.size() / 2);
  std::vector<double> u(81 * m), ustar(81 * m), y(27 * static_cast<std::size_t>(nobs)), w(27 * static_cast<std::size_t>(nobs));
  for (int j = 0; j < m; ++j)
    for (int r = 0; r < 9; ++r)
      for (int c = r; c < 9; ++c) {
        const double v = r == c ? 20.0 + 10.0 * std::fabs(uni(rng)) : uni(rng);
        u[static_cast<std::size_t>(81 * j + 9 * r + c)] = u[static_cast<std::size_t>(81 * j + 9 * c + r)] = v;
      }
  // The engine damps U's diagonal as it loads a row (Marquardt's mode): mu = 1/8 and the clamp [24, 28]
  // inside the diagonal's range [20, 30], so entries are raised, kept and lowered. The diagonal is a multiple
  // of 1/512 below 32, mu times it or a bound a multiple of 1/4096, their sum below 34: 18 bits, exact in
  // float, so U* is exact in both tops and the reference.
  const double mu = 0.125, lo = 24.0, hi = 28.0;
  ustar = u;
  for (int j = 0; j < m; ++j)
    for (int d = 0; d < 9; ++d) {
      double& x = ustar[static_cast<std::size_t>(81 * j + 10 * d)];
      x += mu * std::min(std::max(x, lo), hi);
    }
  for (auto& v : y) v = uni(rng);
  for (auto& v : w) v = uni(rng);
  std::vector<double> s_ref(81 * static_cast<std::size_t>(num_pairs));
  for (int p = 0; p < num_pairs; ++p) {
    const int j = static_cast<int>(pair_cam[2 * p]), k = static_cast<int>(pair_cam[2 * p + 1]);
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c) {
        long double acc = 0;
        for (int t = static_cast<int>(pair_ptr[p]); t < static_cast<int>(pair_ptr[p + 1]); ++t)
          for (int q = 0; q < 3; ++q)
            acc += static_cast<long double>(y[27 * static_cast<std::size_t>(term_y[t]) + 3 * r + q]) *
                   static_cast<long double>(w[27 * static_cast<std::size_t>(term_w[t]) + 3 * c + q]);
        const long double diag = (j == k) ? static_cast<long double>(ustar[81 * j + 9 * r + c]) : 0.0L;
        s_ref[81 * static_cast<std::size_t>(p) + 9 * r + c] = static_cast<double>(diag - acc);
      }
  }
  std::cerr << top << ": " << m << " cameras, " << np << " points, " << nobs << " observations, " << num_pairs
            << " tiles, " << term_y.size() << " terms\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("m", m);
  in.scalar("num_pairs", num_pairs);
  in.entry("pair_cam", pair_cam, 12);
  in.entry("pair_ptr", pair_ptr, 12);
  in.entry("term_y", term_y, 12);
  in.entry("term_w", term_w, 12);
  in.scalar("mu", mu);
  in.scalar("damping", 1);
  in.scalar("lo", lo);
  in.scalar("hi", hi);
  in.entry("u", u, 9);
  in.entry("y", y, 9);
  in.entry("w", w, 9);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": S tiles in pair order, row-major 9x9, summed in long double.");
  out.entry("s_ref", s_ref, 9);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba point inverses
bool write_sba_vinv(const std::string& dir, const std::string& top) {
  const int np = 41;
  std::mt19937 rng(37u);
  // V_i = A A^T + D, A's entries k / 64 and D's diagonal |k| / 64 (|k| <= 64): positive semidefinite,
  // exact in float (multiples of 1/4096 below 5). The top damps it (Marquardt's mode, mu = 1/8, the clamp
  // [1/2, 3] inside the diagonal's range, so entries are raised, kept and lowered) into V*_i, positive
  // definite: mu times an entry or a bound is a multiple of 1/32768, the sum below 6, 18 bits, so V* is exact
  // in float too. The inverse of V* is computed in long double by Gauss-Jordan with partial pivoting (not
  // the kernel's adjugate).
  std::uniform_int_distribution<int> kint(-64, 64);
  const double mu = 0.125, lo = 0.5, hi = 3.0;
  std::vector<double> v(9 * static_cast<std::size_t>(np)), inv(v.size());
  for (int i = 0; i < np; ++i) {
    double a[9], d[3];
    for (double& x : a) x = kint(rng) / 64.0;
    for (double& x : d) x = std::fabs(kint(rng) / 64.0);
    long double m[3][6];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double x = a[3 * r] * a[3 * c] + a[3 * r + 1] * a[3 * c + 1] + a[3 * r + 2] * a[3 * c + 2] + (r == c ? d[r] : 0.0);
        v[9 * static_cast<std::size_t>(i) + 3 * r + c] = x;
        m[r][c] = r == c ? x + mu * std::min(std::max(x, lo), hi) : x;
        m[r][3 + c] = r == c ? 1.0L : 0.0L;
      }
    for (int c = 0; c < 3; ++c) {
      int p = c;
      for (int r = c + 1; r < 3; ++r)
        if (std::fabs(static_cast<double>(m[r][c])) > std::fabs(static_cast<double>(m[p][c]))) p = r;
      for (int k = 0; k < 6; ++k) std::swap(m[c][k], m[p][k]);
      const long double piv = m[c][c];
      for (int k = 0; k < 6; ++k) m[c][k] /= piv;
      for (int r = 0; r < 3; ++r)
        if (r != c) {
          const long double f = m[r][c];
          for (int k = 0; k < 6; ++k) m[r][k] -= f * m[c][k];
        }
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inv[9 * static_cast<std::size_t>(i) + 3 * r + c] = static_cast<double>(m[r][3 + c]);
  }
  std::cerr << top << ": " << np << " points\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("n", np);
  in.scalar("mu", mu);
  in.scalar("damping", 1);
  in.scalar("lo", lo);
  in.scalar("hi", hi);
  in.entry("v", v, 9);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": V*^-1 per point, row-major, Gauss-Jordan in long double.");
  out.entry("vinv_ref", inv, 9);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba Y blocks
bool write_sba_yblocks(const std::string& dir, const std::string& top) {
  const int np = 29, nobs = 133;
  std::mt19937 rng(29u);
  // Values k / 1024 as for the other SBA tops: exact in float; each product and 3-term sum is exact in long
  // double.
  std::uniform_int_distribution<int> kint(-1024, 1024);
  auto uni = [&]() { return kint(rng) / 1024.0; };
  std::vector<double> obs_point(static_cast<std::size_t>(nobs)), w(27 * static_cast<std::size_t>(nobs)),
      vinv(9 * static_cast<std::size_t>(np));
  for (auto& i : obs_point) i = static_cast<double>(rng() % np);
  for (auto* v : {&w, &vinv})
    for (auto& x : *v) x = uni();
  std::vector<double> y(w.size());
  for (std::size_t o = 0; o < static_cast<std::size_t>(nobs); ++o)
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 3; ++c) {
        long double acc = 0;
        for (int q = 0; q < 3; ++q)
          acc += static_cast<long double>(w[27 * o + 3 * r + q]) *
                 static_cast<long double>(vinv[9 * static_cast<std::size_t>(obs_point[o]) + 3 * q + c]);
        y[27 * o + 3 * r + c] = static_cast<double>(acc);
      }
  std::cerr << top << ": " << np << " points, " << nobs << " observations\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("np", np);
  in.entry("obs_point", obs_point, 12);
  in.entry("w", w, 9);
  in.entry("vinv", vinv, 9);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": Y per observation, row-major 9x3, in long double.");
  out.entry("y_ref", y, 9);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba reduced right-hand side
bool write_sba_erhs(const std::string& dir, const std::string& top) {
  const int m = 7, np = 31;
  std::mt19937 rng(19u);
  // Values k / 1024 as for the other SBA tops: exact in float; the long-double sums are exact.
  std::uniform_int_distribution<int> kint(-1024, 1024);
  auto uni = [&]() { return kint(rng) / 1024.0; };
  // Camera lists of uneven length (camera 2 sees nothing), each camera's points ascending (CCS order).
  std::vector<double> cam_ptr{0}, obs_point;
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < np; ++i)
      if (j != 2 && rng() % 3 == 0) obs_point.push_back(i);
    cam_ptr.push_back(static_cast<double>(obs_point.size()));
  }
  const std::size_t nobs = obs_point.size();
  std::vector<double> y(27 * nobs), eps_a(9 * static_cast<std::size_t>(m)), eps_b(3 * static_cast<std::size_t>(np));
  for (auto* v : {&y, &eps_a, &eps_b})
    for (auto& x : *v) x = uni();
  std::vector<double> e(9 * static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j)
    for (int r = 0; r < 9; ++r) {
      long double acc = 0;
      for (int o = static_cast<int>(cam_ptr[j]); o < static_cast<int>(cam_ptr[j + 1]); ++o)
        for (int q = 0; q < 3; ++q)
          acc += static_cast<long double>(y[27 * static_cast<std::size_t>(o) + 3 * r + q]) *
                 static_cast<long double>(eps_b[3 * static_cast<std::size_t>(obs_point[o]) + q]);
      e[9 * static_cast<std::size_t>(j) + r] = static_cast<double>(static_cast<long double>(eps_a[9 * j + r]) - acc);
    }
  std::cerr << top << ": " << m << " cameras, " << np << " points, " << nobs << " observations\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("m", m);
  in.scalar("np", np);
  in.entry("cam_ptr", cam_ptr, 12);
  in.entry("obs_point", obs_point, 12);
  in.entry("y", y, 9);
  in.entry("eps_a", eps_a, 9);
  in.entry("eps_b", eps_b, 3);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": e per camera, from sums in long double.");
  out.entry("e_ref", e, 9);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba jacobian
// The BAL projection written apart from the kernel's: the point rotated by Rodrigues' formula
// X cos t + (w x X) sin t / t + w (w . X)(1 - cos t) / t^2 (the kernel forms R), then P = R X + t,
// p = -P / P_z, x = f (1 + k1 rho + k2 rho^2) p.
template <class S>
void bal_project(const S c[9], const S X[3], S x[2]) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S t2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  const S t = sqrt(t2);
  const S ct = cos(t), st = sin(t);
  const S wx[3] = {c[1] * X[2] - c[2] * X[1], c[2] * X[0] - c[0] * X[2], c[0] * X[1] - c[1] * X[0]};
  const S wd = c[0] * X[0] + c[1] * X[1] + c[2] * X[2];
  S P[3];
  for (int r = 0; r < 3; ++r) P[r] = X[r] * ct + wx[r] * (st / t) + c[r] * wd * ((S(1) - ct) / t2) + c[3 + r];
  const S px = -P[0] / P[2], py = -P[1] / P[2];
  const S rho = px * px + py * py;
  const S fr = c[6] * (S(1) + c[7] * rho + c[8] * rho * rho);
  x[0] = fr * px;
  x[1] = fr * py;
}

bool write_sba_jacobian(const std::string& dir, const std::string& top) {
  const int m = 6, np = 40;
  std::mt19937 rng(37u);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uni = [&](double lo, double hi) { return to_float(lo + (hi - lo) * u01(rng)); };
  // Cameras: rotations of 0.1 to 1 rad, points 4 to 8 focal units in front (the kernel's p = -P / P_z:
  // P_z < 0), small distortion; every value rounded to float.
  std::vector<double> cams(9 * static_cast<std::size_t>(m)), pts(3 * static_cast<std::size_t>(np));
  for (int j = 0; j < m; ++j) {
    double* c = &cams[9 * static_cast<std::size_t>(j)];
    double w[3] = {u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5};
    const double len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double theta = 0.1 + 0.9 * u01(rng);
    for (int k = 0; k < 3; ++k) c[k] = to_float(w[k] / len * theta);
    c[3] = uni(-0.2, 0.2), c[4] = uni(-0.2, 0.2), c[5] = uni(-7, -5);
    c[6] = uni(400, 900), c[7] = uni(-0.1, 0.1), c[8] = uni(-0.1, 0.1);
  }
  for (auto& v : pts) v = uni(-1, 1);
  // Camera lists of uneven length (camera 2 sees nothing), each camera's points ascending (CCS order); only
  // observations whose depth and radius are within the header's bounds are kept.
  std::vector<double> cam_ptr{0}, obs_point, measured;
  typedef Eigen::Matrix<long double, 12, 1> Grad;
  typedef Eigen::AutoDiffScalar<Grad> Ad;
  std::vector<double> rec, abs_eps;
  long double cost = 0;
  const int loss = 2;           // Cauchy (hls/common/robust_loss.hpp)
  const double loss_scale = 4;  // px: residuals of 1 to 12 px below and above it
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < np; ++i) {
      if (j == 2 || rng() % 2 == 0) continue;
      Ad c[9], X[3], x[2];
      for (int k = 0; k < 9; ++k) c[k] = Ad(static_cast<long double>(cams[9 * j + k]), 12, k < 9 ? k : 0);
      for (int k = 0; k < 3; ++k) X[k] = Ad(static_cast<long double>(pts[3 * i + k]), 12, 9 + k);
      bal_project(c, X, x);
      // The depth and radius of the header's bounds, from the plain projection.
      long double cl[9], Xl[3], xl[2];
      for (int k = 0; k < 9; ++k) cl[k] = cams[9 * j + k];
      for (int k = 0; k < 3; ++k) Xl[k] = pts[3 * i + k];
      bal_project(cl, Xl, xl);
      const long double r = std::sqrt(xl[0] * xl[0] + xl[1] * xl[1]) / cl[6];
      if (r > 0.5L) continue;
      obs_point.push_back(i);
      const double mx = to_float(static_cast<double>(x[0].value()) + (u01(rng) - 0.5) * 24);
      const double my = to_float(static_cast<double>(x[1].value()) + (u01(rng) - 0.5) * 24);
      measured.push_back(mx);
      measured.push_back(my);
      const long double e0 = mx - x[0].value(), e1 = my - x[1].value();
      const long double s2 = e0 * e0 + e1 * e1;
      const long double w = std::sqrt(1.0L / (1.0L + s2 / (loss_scale * loss_scale)));
      cost += 0.5L * loss_scale * loss_scale * std::log1p(s2 / (loss_scale * loss_scale));
      abs_eps.push_back(static_cast<double>(std::sqrt(s2)));
      // The record: B (2x3, row-major), eps, A (2x9): d x^ / d b and d x^ / d a.
      for (int row = 0; row < 2; ++row)
        for (int k = 0; k < 3; ++k) rec.push_back(static_cast<double>(w * x[row].derivatives()(9 + k)));
      rec.push_back(static_cast<double>(w * e0));
      rec.push_back(static_cast<double>(w * e1));
      for (int row = 0; row < 2; ++row)
        for (int k = 0; k < 9; ++k) rec.push_back(static_cast<double>(w * x[row].derivatives()(k)));
    }
    cam_ptr.push_back(static_cast<double>(obs_point.size()));
  }
  std::cerr << top << ": " << m << " cameras, " << np << " points, " << obs_point.size() << " observations\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("m", m);
  in.scalar("np", np);
  in.entry("cam_ptr", cam_ptr, 12);
  in.entry("obs_point", obs_point, 12);
  in.entry("cameras", cams, 9);
  in.entry("points", pts, 3);
  in.entry("measured", measured, 2);
  in.scalar("loss", loss);
  in.scalar("loss_scale", loss_scale);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": each observation's record B, eps, A times sqrt(rho'), by forward-mode");
  out.comment("derivatives of a Rodrigues projection in long double; cost_ref: 1/2 sum rho(|eps|^2) (Cauchy), abs_eps:");
  out.comment("each observation's |eps| before the weight.");
  out.entry("rec_ref", rec, 13);
  out.scalar("cost_ref", static_cast<double>(cost));
  out.entry("abs_eps", abs_eps, 6);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba camera blocks
bool write_sba_camblocks(const std::string& dir, const std::string& top) {
  const int m = 7;
  std::mt19937 rng(29u);
  // Values k / 1024 as for the other SBA tops: exact in float; the long-double sums are exact.
  std::uniform_int_distribution<int> kint(-1024, 1024);
  auto uni = [&]() { return kint(rng) / 1024.0; };
  // Cameras of uneven length (camera 2 sees nothing, camera 4 more than the lanes many times over).
  std::vector<double> cam_ptr{0};
  for (int j = 0; j < m; ++j) cam_ptr.push_back(cam_ptr.back() + (j == 2 ? 0 : j == 4 ? 61 : 1 + rng() % 12));
  const std::size_t nobs = static_cast<std::size_t>(cam_ptr.back());
  std::vector<double> a(18 * nobs), b(6 * nobs), eps(2 * nobs);
  for (auto* v : {&a, &b, &eps})
    for (auto& x : *v) x = uni();
  std::vector<double> u(81 * static_cast<std::size_t>(m)), w(27 * nobs), eps_a(9 * static_cast<std::size_t>(m)),
      pt(9 * nobs);
  for (std::size_t o = 0; o < nobs; ++o) {
    std::size_t e = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c, ++e)
        pt[9 * o + e] = static_cast<double>(static_cast<long double>(b[6 * o + r]) * b[6 * o + c] +
                                            static_cast<long double>(b[6 * o + 3 + r]) * b[6 * o + 3 + c]);
    for (int r = 0; r < 3; ++r, ++e)
      pt[9 * o + e] = static_cast<double>(static_cast<long double>(b[6 * o + r]) * eps[2 * o] +
                                          static_cast<long double>(b[6 * o + 3 + r]) * eps[2 * o + 1]);
  }
  for (std::size_t o = 0; o < nobs; ++o)
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 3; ++c)
        w[27 * o + 3 * r + c] = static_cast<double>(static_cast<long double>(a[18 * o + r]) * b[6 * o + c] +
                                                    static_cast<long double>(a[18 * o + 9 + r]) * b[6 * o + 3 + c]);
  for (int j = 0; j < m; ++j) {
    const std::size_t o0 = static_cast<std::size_t>(cam_ptr[j]), o1 = static_cast<std::size_t>(cam_ptr[j + 1]);
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < 9; ++c) {
        long double acc = 0;
        for (std::size_t o = o0; o < o1; ++o)
          acc += static_cast<long double>(a[18 * o + r]) * a[18 * o + c] +
                 static_cast<long double>(a[18 * o + 9 + r]) * a[18 * o + 9 + c];
        u[81 * static_cast<std::size_t>(j) + 9 * r + c] = static_cast<double>(acc);
      }
      long double g = 0;
      for (std::size_t o = o0; o < o1; ++o)
        g += static_cast<long double>(a[18 * o + r]) * eps[2 * o] + static_cast<long double>(a[18 * o + 9 + r]) * eps[2 * o + 1];
      eps_a[9 * static_cast<std::size_t>(j) + r] = static_cast<double>(g);
    }
  }
  std::cerr << top << ": " << m << " cameras, " << nobs << " observations\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("m", m);
  in.entry("cam_ptr", cam_ptr, 12);
  in.entry("a", a, 9);
  in.entry("b", b, 6);
  in.entry("eps", eps, 2);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": U and eps_a per camera, W and the point terms per observation, from");
  out.comment("sums in long double.");
  out.entry("u_ref", u, 9);
  out.entry("w_ref", w, 9);
  out.entry("pt_ref", pt, 9);
  out.entry("eps_a_ref", eps_a, 9);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba point blocks
bool write_sba_ptblocks(const std::string& dir, const std::string& top) {
  const int np = 41;
  std::mt19937 rng(31u);
  // Values k / 1024 as for the other SBA tops: exact in float; the long-double sums are exact.
  std::uniform_int_distribution<int> kint(-1024, 1024);
  auto uni = [&]() { return kint(rng) / 1024.0; };
  std::uniform_int_distribution<int> views(1, 6);
  // Lists of uneven length (point 4 seen by nobody, point 7 by 23 observations), the observations numbered
  // in an order unrelated to the points' (the CCS order of some cameras).
  std::vector<double> point_ptr{0};
  std::vector<int> lens;
  for (int i = 0; i < np; ++i) {
    lens.push_back(i == 4 ? 0 : i == 7 ? 23 : views(rng));
    point_ptr.push_back(point_ptr.back() + lens.back());
  }
  const std::size_t nobs = static_cast<std::size_t>(point_ptr.back());
  std::vector<int> order(nobs);
  for (std::size_t o = 0; o < nobs; ++o) order[o] = static_cast<int>(o);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<double> point_obs(order.begin(), order.end());
  std::vector<double> pt(9 * nobs);
  for (auto& x : pt) x = uni();
  std::vector<double> v(9 * static_cast<std::size_t>(np)), eps_b(3 * static_cast<std::size_t>(np));
  for (int i = 0; i < np; ++i) {
    long double acc[9] = {0};
    for (int k = static_cast<int>(point_ptr[i]); k < static_cast<int>(point_ptr[i + 1]); ++k)
      for (int e = 0; e < 9; ++e) acc[e] += pt[9 * static_cast<std::size_t>(point_obs[k]) + e];
    const int upper[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) v[9 * static_cast<std::size_t>(i) + 3 * r + c] = static_cast<double>(acc[upper[r][c]]);
      eps_b[3 * static_cast<std::size_t>(i) + r] = static_cast<double>(acc[6 + r]);
    }
  }
  std::cerr << top << ": " << np << " points, " << nobs << " observations\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp; point terms as");
  in.comment("hls/sba/camera_blocks.hpp writes them (the upper triangle of B^T B, then B^T eps).");
  in.scalar("np", np);
  in.entry("point_ptr", point_ptr, 12);
  in.entry("point_obs", point_obs, 12);
  in.entry("pt", pt, 9);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": V and eps_b per point, from sums in long double.");
  out.entry("v_ref", v, 9);
  out.entry("eps_b_ref", eps_b, 3);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba back substitution
bool write_sba_backsub(const std::string& dir, const std::string& top) {
  const int m = 9, np = 37;
  std::mt19937 rng(13u);
  // Values k / 1024, |k| <= 1024, as for the S tiles: exact in float, so both tops see the same inputs and
  // only their arithmetic rounds; the long-double reference is exact for the sums (each product has 20
  // fraction bits) and rounds only in the final 3x3 product, at 2^-64.
  std::uniform_int_distribution<int> kint(-1024, 1024);
  auto uni = [&]() { return kint(rng) / 1024.0; };
  std::uniform_int_distribution<int> views(1, 6);
  // Lists of uneven length (1 .. 6 cameras per point, point 3 seen by every camera), so lanes idle.
  std::vector<std::set<int>> cams_of(np);
  for (int i = 0; i < np; ++i) {
    const int want = i == 3 ? m : views(rng);
    while (static_cast<int>(cams_of[static_cast<std::size_t>(i)].size()) < want)
      cams_of[static_cast<std::size_t>(i)].insert(static_cast<int>(rng() % m));
  }
  // CCS order (per camera, its points ascending), then each point's list of its observations.
  std::vector<double> obs_camera, point_ptr{0}, point_obs;
  std::map<std::pair<int, int>, int> obs;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < np; ++i)
      if (cams_of[static_cast<std::size_t>(i)].count(j)) {
        obs[{i, j}] = static_cast<int>(obs_camera.size());
        obs_camera.push_back(j);
      }
  for (int i = 0; i < np; ++i) {
    for (int j : cams_of[static_cast<std::size_t>(i)]) point_obs.push_back(obs[{i, j}]);
    point_ptr.push_back(static_cast<double>(point_obs.size()));
  }
  const std::size_t nobs = obs_camera.size();
  std::vector<double> w(27 * nobs), vinv(9 * static_cast<std::size_t>(np)), eps_b(3 * static_cast<std::size_t>(np)),
      delta_a(9 * static_cast<std::size_t>(m));
  for (auto* v : {&w, &vinv, &eps_b, &delta_a})
    for (auto& x : *v) x = uni();
  std::vector<double> delta_b(3 * static_cast<std::size_t>(np));
  for (int i = 0; i < np; ++i) {
    long double rhs[3];
    for (int c = 0; c < 3; ++c) {
      long double acc = 0;
      for (int k = static_cast<int>(point_ptr[i]); k < static_cast<int>(point_ptr[i + 1]); ++k) {
        const std::size_t o = static_cast<std::size_t>(point_obs[k]), j = static_cast<std::size_t>(obs_camera[o]);
        for (int r = 0; r < 9; ++r)
          acc += static_cast<long double>(w[27 * o + 3 * r + c]) * static_cast<long double>(delta_a[9 * j + r]);
      }
      rhs[c] = static_cast<long double>(eps_b[3 * static_cast<std::size_t>(i) + c]) - acc;
    }
    for (int r = 0; r < 3; ++r) {
      long double d = 0;
      for (int c = 0; c < 3; ++c) d += static_cast<long double>(vinv[9 * static_cast<std::size_t>(i) + 3 * r + c]) * rhs[c];
      delta_b[3 * static_cast<std::size_t>(i) + r] = static_cast<double>(d);
    }
  }
  std::cerr << top << ": " << m << " cameras, " << np << " points, " << nobs << " observations\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/sba_layout.hpp.");
  in.scalar("m", m);
  in.scalar("n", np);
  in.entry("point_ptr", point_ptr, 12);
  in.entry("point_obs", point_obs, 12);
  in.entry("obs_camera", obs_camera, 12);
  in.entry("w", w, 9);
  in.entry("vinv", vinv, 9);
  in.entry("eps_b", eps_b, 3);
  in.entry("delta_a", delta_a, 9);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": delta_b per point, from sums in long double.");
  out.entry("delta_b_ref", delta_b, 3);
  return in.close() && out.close();
}

// ---------------------------------------------------------------- sba reduced solve (PCG)
// A reduced camera system of a camera sequence (a video's): every point is seen by 2 to 4 cameras within 3
// of its first one, a few loop-closure points by one of the first and one of the last 4 cameras. S = D +
// sum_p J_p^T J_p, J_p a 3 x 9 block per camera of the point (entries k / 16, |k| <= 16), D a positive
// diagonal (entries 1/8 .. 1/2): tiles for exactly the co-observing pairs (j <= k) and every camera's
// diagonal. Products are multiples of 1/256 and the entries stay below 2^5 (checked below), so S is exact
// in float and in the long-double sums. e = S x_true (x_true's entries k / 16) rounded to float: the
// solution is of x_true's size, so |S| |x*| / |e| is a few and float's attainable accuracy (a few u |S| |x|
// per CG step) is far below its tolerance. kappa(S) ~ 115 and kappa(M^-1 S) ~ 39 (printed) take the float
// top past two residual replacements and the double one past five. The reference x* solves S x = e by
// Cholesky in long double (not CG); the eigenvalues of S and the smallest of the diagonal tiles (the
// Schur-Jacobi blocks) by Eigen's symmetric eigensolver in double, for the testbench's bounds.
bool write_sba_pcg(const std::string& dir, const std::string& top, const std::string& scalar) {
  const int m = 40, np = 200, n = 9 * m;
  std::mt19937 rng(43u);
  std::uniform_int_distribution<int> kint(-16, 16);
  std::vector<std::vector<int>> cams_of(np);
  for (int i = 0; i < np; ++i) {
    std::set<int> s;
    if (i < 8) {
      s = {i % 4, m - 4 + (i / 2) % 4};
    } else {
      const int c0 = static_cast<int>(rng() % (m - 3));
      const std::size_t views = 2 + rng() % 3;
      s.insert(c0);
      while (s.size() < views) s.insert(c0 + 1 + static_cast<int>(rng() % 3));
    }
    cams_of[static_cast<std::size_t>(i)].assign(s.begin(), s.end());
  }
  typedef Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> MatL;
  typedef Eigen::Matrix<long double, Eigen::Dynamic, 1> VecL;
  MatL S = MatL::Zero(n, n);
  std::set<std::pair<int, int>> pairs;
  for (int j = 0; j < m; ++j) {
    pairs.insert({j, j});
    for (int d = 0; d < 9; ++d) S(9 * j + d, 9 * j + d) = (1 + rng() % 4) / 8.0L;
  }
  for (const auto& cams : cams_of) {
    MatL J(3, 9 * static_cast<int>(cams.size()));
    for (int r = 0; r < J.rows(); ++r)
      for (int c = 0; c < J.cols(); ++c) J(r, c) = kint(rng) / 16.0L;
    for (std::size_t a = 0; a < cams.size(); ++a)
      for (std::size_t b = 0; b < cams.size(); ++b) {
        S.block(9 * cams[a], 9 * cams[b], 9, 9) += J.middleCols(9 * a, 9).transpose() * J.middleCols(9 * b, 9);
        if (cams[a] <= cams[b]) pairs.insert({cams[a], cams[b]});
      }
  }
  VecL x_true(n);
  for (int k = 0; k < n; ++k) x_true(k) = kint(rng) / 16.0L;
  const VecL e_exact = S * x_true;
  VecL e(n);
  for (int k = 0; k < n; ++k) e(k) = to_float(static_cast<double>(e_exact(k)));
  const VecL x_ref = S.llt().solve(e);
  const Eigen::MatrixXd Sd = S.cast<double>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Sd, Eigen::EigenvaluesOnly);
  double block_min = 1e300;
  for (int j = 0; j < m; ++j) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> be(Sd.block(9 * j, 9 * j, 9, 9), Eigen::EigenvaluesOnly);
    block_min = std::min(block_min, be.eigenvalues()(0));
  }
  // The preconditioned system's spread (diagnostic only: it sets the iterations).
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < m; ++j) M.block(9 * j, 9 * j, 9, 9) = Sd.block(9 * j, 9 * j, 9, 9);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> pe(Sd, M, Eigen::EigenvaluesOnly);
  std::vector<double> pair_cam, diag_pair(static_cast<std::size_t>(m)), s, ev, xr;
  for (const auto& jk : pairs) {
    if (jk.first == jk.second) diag_pair[static_cast<std::size_t>(jk.first)] = static_cast<double>(pair_cam.size() / 2);
    pair_cam.push_back(jk.first);
    pair_cam.push_back(jk.second);
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c) {
        const double v = static_cast<double>(S(9 * jk.first + r, 9 * jk.second + c));
        if (v != to_float(v)) {
          std::cerr << top << ": an S entry is not exact in float\n";
          return false;
        }
        s.push_back(v);
      }
  }
  for (int k = 0; k < n; ++k) {
    ev.push_back(static_cast<double>(e(k)));
    xr.push_back(static_cast<double>(x_ref(k)));
  }
  const double tolerance = scalar == "float" ? to_float(1e-4) : 1e-10;
  std::cerr << top << ": " << m << " cameras, " << np << " points, " << pairs.size() << " tiles, kappa(S) "
            << eig.eigenvalues()(n - 1) / eig.eigenvalues()(0) << ", kappa(M^-1 S) "
            << pe.eigenvalues()(n - 1) / pe.eigenvalues()(0) << "\n";
  Writer in(dir + "/input.txt");
  in.comment("Golden input of " + top + " (written by lmhls_handoff_golden; regenerate with");
  in.comment("scripts/make_handoff_golden.sh, do not edit). Layout: hls/sba/pcg_solve_packed.hpp; S tiles (j, k),");
  in.comment("j <= k, row-major 9x9 in pair order, e 9 per camera.");
  in.scalar("m", m);
  in.scalar("num_pairs", static_cast<double>(pairs.size()));
  in.scalar("tolerance", tolerance);
  in.scalar("max_iterations", 200);
  in.scalar("model_tolerance", 0);
  in.entry("pair_cam", pair_cam, 12);
  in.entry("diag_pair", diag_pair, 12);
  in.entry("s", s, 9);
  in.entry("e", ev, 9);
  Writer out(dir + "/expected.txt");
  out.comment("Golden output of " + top + ": x_ref solves S x = e (Cholesky in long double); lambda_min and");
  out.comment("lambda_max of S, block_lambda_min the smallest eigenvalue of the diagonal tiles (Eigen, double).");
  out.entry("x_ref", xr, 9);
  out.scalar("lambda_min", eig.eigenvalues()(0));
  out.scalar("lambda_max", eig.eigenvalues()(n - 1));
  out.scalar("block_lambda_min", block_min);
  return in.close() && out.close();
}

// A kind without a generator is an error, not another kind's data.
bool unknown_arch(const std::string& top, const std::string& arch) {
  std::cerr << "lmhls_handoff_golden: " << top << ": no golden generator for sba arch '" << arch << "'\n";
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: lmhls_handoff_golden SHIPPED_TOPS_LIST OUTPUT_DIR\n";
    return 2;
  }
  std::ifstream list(argv[1]);
  if (!list) {
    std::cerr << "lmhls_handoff_golden: cannot read " << argv[1] << "\n";
    return 2;
  }
  const std::string root = argv[2];
  mkdir(root.c_str(), 0755);
  std::string line;
  int written = 0;
  while (std::getline(list, line)) {
    std::istringstream cols(line);
    std::string name, kernel;
    if (!(cols >> name) || name[0] == '#' || !(cols >> kernel)) continue;
    const std::string dir = root + "/" + name;
    mkdir(dir.c_str(), 0755);
    bool ok = false;
    if (kernel == "rfm") {
      ok = write_rfm(dir, name);
    } else if (kernel == "sba") {
      std::string arch, scalar;
      cols >> arch >> scalar;
      ok = arch == "backsub"     ? write_sba_backsub(dir, name)
           : arch == "camblocks" ? write_sba_camblocks(dir, name)
           : arch == "jacobian"  ? write_sba_jacobian(dir, name)
           : arch == "ptblocks"  ? write_sba_ptblocks(dir, name)
           : arch == "erhs"      ? write_sba_erhs(dir, name)
           : arch == "yblocks"   ? write_sba_yblocks(dir, name)
           : arch == "vinv"      ? write_sba_vinv(dir, name)
           : arch == "pcg"       ? write_sba_pcg(dir, name, scalar)
           : arch.compare(0, 8, "stile_ii") == 0 ? write_sba(dir, name)
                                 : unknown_arch(name, arch);
    } else {
      std::cerr << "lmhls_handoff_golden: " << name << ": no golden generator for kernel '" << kernel << "'\n";
    }
    if (!ok) return 1;
    ++written;
  }
  std::cerr << "lmhls_handoff_golden: wrote golden data of " << written << " top(s) under " << root << "\n";
  return written > 0 ? 0 : 1;
}
