#include "host/image/degeneracy.hpp"

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace lmhls::image {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

double log10_choose(int n, int k) {
  if (k < 0 || k > n) return 0;
  return (std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)) / std::log(10.0);
}

// log10 P(X >= m) for X ~ Poisson(lambda): the random support of a model is a sum of rare independent
// events (Poisson limit of the binomial, also right when the per-match probabilities differ).
double log10_poisson_tail(double lambda, int m) {
  if (m <= 0) return 0;
  if (lambda <= 0) return -300;
  if (lambda >= m) return 0;  // the mean already reaches m: not rare (log10 of something near 1)
  double log_sum = -INFINITY;
  for (int j = m; j < m + 400; ++j) {
    const double term = -lambda + j * std::log(lambda) - std::lgamma(j + 1.0);
    log_sum = std::max(log_sum, term) + std::log1p(std::exp(std::min(log_sum, term) - std::max(log_sum, term)));
    if (term < log_sum - 40) break;
  }
  return std::min(0.0, log_sum / std::log(10.0));
}

double distance_to_line(const Vector3d& l, const Vector3d& x) { return std::abs(l.dot(x)) / l.head<2>().norm(); }

Vector3d transfer(const Matrix3d& H, const Match& m) {
  const Vector3d y = H * Vector3d(m.x1, m.y1, 1);
  return y / y.z();
}

Matrix3d cross_matrix(const Vector3d& v) {
  Matrix3d M;
  M << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return M;
}

}  // namespace

double log10_nfa(int n, int sample, int k, double p) {
  if (k <= sample) return log10_choose(n, sample);
  return log10_choose(n, sample) + log10_poisson_tail((n - sample) * std::min(1.0, p), k - sample);
}

double rotation_residual(const Matrix3d& H, double cx, double cy, double size) {
  double best = INFINITY;
  // Focal lengths from 0.2x to 10x the image size (fields of view from ~5 to ~140 degrees), log-spaced.
  for (int k = 0; k <= 400; ++k) {
    const double f = size * 0.2 * std::pow(50.0, k / 400.0);
    Matrix3d K;
    K << f, 0, cx, 0, f, cy, 0, 0, 1;
    Matrix3d M = K.inverse() * H * K;
    const double det = M.determinant();
    if (!(std::abs(det) > 0)) continue;
    M /= std::cbrt(det);
    best = std::min(best, (M.transpose() * M - Matrix3d::Identity()).norm());
  }
  return best;
}

SceneAnalysis analyse_scene(const std::vector<Match>& matches, const Matrix3d& F, double threshold_px,
                            const ImageFrame& frame) {
  SceneAnalysis a;
  const int n = static_cast<int>(matches.size());
  const double t = 2 * threshold_px;
  a.gate_px = t;
  // Image-2 area for the chance probabilities: the given size, else the matches' bounding box.
  double w2 = frame.width2, h2 = frame.height2, w1 = frame.width1, h1 = frame.height1;
  if (!(w2 > 0 && h2 > 0) || !(w1 > 0 && h1 > 0)) {
    double X1 = 0, Y1 = 0, X2 = 0, Y2 = 0;
    for (const Match& m : matches) X1 = std::max(X1, m.x1), Y1 = std::max(Y1, m.y1), X2 = std::max(X2, m.x2),
                                   Y2 = std::max(Y2, m.y2);
    if (!(w1 > 0 && h1 > 0)) w1 = X1 + 1, h1 = Y1 + 1;
    if (!(w2 > 0 && h2 > 0)) w2 = X2 + 1, h2 = Y2 + 1;
  }
  const double area2 = std::max(1.0, w2 * h2), diag2 = std::hypot(w2, h2);

  // 1. F. A random point of image 2 is within t of a given line with probability <= 2 t * chord / area, the
  // chord at most the diagonal.
  for (const Match& m : matches) {
    const Vector3d l = F * Vector3d(m.x1, m.y1, 1);
    a.support_f += l.head<2>().norm() > 0 && distance_to_line(l, Vector3d(m.x2, m.y2, 1)) <= t;
  }
  a.log10_nfa_f = log10_nfa(n, 7, a.support_f, 2 * t * diag2 / area2);
  a.f_meaningful = a.log10_nfa_f < 0;

  // 2. H. A random point of image 2 is within t of H x with probability pi t^2 / area.
  if (n >= 4) {
    std::vector<cv::Point2d> p1, p2;
    for (const Match& m : matches) p1.emplace_back(m.x1, m.y1), p2.emplace_back(m.x2, m.y2);
    cv::theRNG().state = 0x51ed270b27a3f1c5ULL;
    cv::Mat Hcv;
    try {
      Hcv = cv::findHomography(p1, p2, cv::RANSAC, t, cv::noArray(), 5000, 0.999);
    } catch (const cv::Exception&) {
    }
    if (!Hcv.empty()) {
      cv::cv2eigen(Hcv, a.H);
      for (const Match& m : matches) a.support_h += (transfer(a.H, m).head<2>() - Eigen::Vector2d(m.x2, m.y2)).norm() <= t;
      a.log10_nfa_h = log10_nfa(n, 4, a.support_h, M_PI * t * t / area2);
      a.has_plane = a.log10_nfa_h < 0;
    }
  }

  // 3. Parallax. An off-plane match (x, x') with parallax r = |x' - Hx| is consistent with an epipole e' if x'
  // lies within t of the line through Hx and e'; for a random direction that happens with probability about
  // 2 t / (pi r).
  if (a.has_plane) {
    std::vector<int> off;
    std::vector<Vector3d> line, image2, moved;
    std::vector<double> chance;
    for (int i = 0; i < n; ++i) {
      const Vector3d hx = transfer(a.H, matches[i]);
      const Vector3d x2(matches[i].x2, matches[i].y2, 1);
      const double r = (hx - x2).head<2>().norm();
      if (!(r > 2 * t)) continue;
      off.push_back(i);
      line.push_back(hx.cross(x2));
      image2.push_back(x2);
      moved.push_back(hx);
      chance.push_back(std::min(1.0, 2 * t / (M_PI * r)));
    }
    a.off_plane = static_cast<int>(off.size());
    const int m = a.off_plane;
    if (m >= 2) {
      // Epipole hypotheses from pairs of off-plane lines: all pairs when few, else a fixed pseudo-random draw.
      std::vector<std::pair<int, int>> pairs;
      if (m <= 70) {
        for (int i = 0; i < m; ++i)
          for (int j = i + 1; j < m; ++j) pairs.emplace_back(i, j);
      } else {
        std::mt19937 rng(12345);
        std::uniform_int_distribution<int> pick(0, m - 1);
        for (int k = 0; k < 2500; ++k) {
          const int i = pick(rng), j = pick(rng);
          if (i != j) pairs.emplace_back(i, j);
        }
      }
      int best = -1;
      Vector3d best_e = Vector3d::Zero();
      double best_chance = 0;
      for (const auto& [i, j] : pairs) {
        const Vector3d e = line[i].cross(line[j]);
        if (!(e.norm() > 0)) continue;
        int support = 0;
        double lambda = 0;
        for (int k = 0; k < m; ++k) {
          const Vector3d l = e.cross(moved[k]);
          if (!(l.head<2>().norm() > 0)) continue;
          support += distance_to_line(l, image2[k]) <= t;
          if (k != i && k != j) lambda += chance[k];
        }
        if (support > best) best = support, best_e = e, best_chance = lambda;
      }
      if (best >= 0) {
        a.support_parallax = best;
        a.F_parallax = canonical_fundamental(cross_matrix(best_e) * a.H);
        const double mean_chance = m > 2 ? best_chance / (m - 2) : 1.0;
        a.log10_nfa_parallax = log10_nfa(m, 2, best, mean_chance);
        a.parallax = a.log10_nfa_parallax < 0;
      }
    }
    // The robust F itself, restricted to the off-plane matches: if it explains more of them than 7 fitted
    // points plus chance, the parallax is real even when no single pair of lines gave a meaningful epipole
    // (few matches, small parallax).
    if (!a.parallax && m > 7) {
      std::vector<Match> off_matches;
      for (int i : off) off_matches.push_back(matches[i]);
      for (const Match& mm : off_matches) {
        const Vector3d l = F * Vector3d(mm.x1, mm.y1, 1);
        a.off_plane_support_f += l.head<2>().norm() > 0 && distance_to_line(l, Vector3d(mm.x2, mm.y2, 1)) <= t;
      }
      a.log10_nfa_off_plane_f = log10_nfa(m, 7, a.off_plane_support_f, 2 * t * diag2 / area2);
      a.parallax = a.log10_nfa_off_plane_f < 0;
    }
    if (!a.parallax) {
      a.rotation_residual = rotation_residual(a.H, (w1 - 1) / 2, (h1 - 1) / 2, std::max(w1, h1));
      // A rotation estimated from matches with sub-pixel noise over hundreds of pixels has a residual of about
      // 1e-3; 0.02 is an order of magnitude above. (The residual of a plane is about 0.3-0.8 t/d: a plane more than
      // ~30 baselines away gives nearly the same
      // H as a rotation: its translation is unobservable, and "rotation" is then the right report.)
      a.degenerate = a.rotation_residual < 0.02 ? "rotation" : "planar";
    }
  }
  return a;
}

}  // namespace lmhls::image
