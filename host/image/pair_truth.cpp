#include "host/image/pair_truth.hpp"

#include <cmath>
#include <fstream>
#include <random>

#include "host/common/errors.hpp"

namespace lmhls {
namespace image {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Match> read_annotated_matches(const std::string& path) {
  std::ifstream in(path);
  std::vector<Match> out;
  double x1, y1, w1, x2, y2, w2, flag;
  while (in >> x1 >> y1 >> w1 >> x2 >> y2 >> w2 >> flag)
    if (flag == 1) out.push_back({x1, y1, x2, y2});
  return out;
}

PairTruth calibrated_truth(const StrechaCamera& a, const StrechaCamera& b) {
  if (a.width <= 1 || b.width <= 1)
    fail(ExitCode::kInputMalformed, "a calibrated pair's .camera files need the image size (line 9)");
  const Matrix3d R = b.R * a.R.transpose();
  const Vector3d t = b.t() - R * a.t();
  Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  PairTruth truth;
  truth.F_true = canonical_fundamental(b.K.inverse().transpose() * tx * R * a.K.inverse());
  truth.width1 = a.width;
  truth.height1 = a.height;
  truth.width2 = b.width;
  truth.height2 = b.height;
  return truth;
}

namespace {

double line_distance(const Vector3d& l, const Vector3d& x) { return std::abs(l.dot(x)) / l.head<2>().norm(); }

// One half of Zhang's distance: points in image `from`, partners on G_true's lines in image `to` (G maps
// `from` points to lines in `to`).
void zhang_half(const Matrix3d& F, const Matrix3d& G_true, int w_from, int h_from, int w_to, int h_to,
                std::mt19937_64& rng, int count, std::vector<double>& out) {
  std::uniform_real_distribution<double> ux(0, w_from - 1), uy(0, h_from - 1), u01(0, 1);
  for (int k = 0, draws = 0; k < count && draws < 100 * count; ++draws) {
    const Vector3d x(ux(rng), uy(rng), 1);
    const Vector3d l = G_true * x;
    std::vector<Eigen::Vector2d> ends;
    const double W = w_to - 1, H = h_to - 1;
    if (std::abs(l.y()) > 1e-12)
      for (double X : {0.0, W}) {
        const double Y = -(l.z() + l.x() * X) / l.y();
        if (Y >= 0 && Y <= H) ends.emplace_back(X, Y);
      }
    if (std::abs(l.x()) > 1e-12)
      for (double Y : {0.0, H}) {
        const double X = -(l.z() + l.y() * Y) / l.x();
        if (X >= 0 && X <= W) ends.emplace_back(X, Y);
      }
    if (ends.size() < 2) continue;  // the true epipolar line misses image `to`: draw again
    const Eigen::Vector2d p = ends[0] + u01(rng) * (ends[1] - ends[0]);
    const Vector3d y(p.x(), p.y(), 1);
    out.push_back(0.5 * (line_distance(F * x, y) + line_distance(F.transpose() * y, x)));
    ++k;
  }
}

}  // namespace

double f_error_px(const Matrix3d& F, const PairTruth& t) {
  if (t.F_true) {
    std::mt19937_64 rng(12345);
    std::vector<double> d;
    zhang_half(F, *t.F_true, t.width1, t.height1, t.width2, t.height2, rng, 2000, d);
    zhang_half(Matrix3d(F.transpose()), Matrix3d(t.F_true->transpose()), t.width2, t.height2, t.width1, t.height1,
               rng, 2000, d);
    return d.empty() ? INFINITY : rms(d);
  }
  return rms(fundamental_residuals_px(F, t.annotated, RfmResidual::kSymmetric));
}

}  // namespace image
}  // namespace lmhls
