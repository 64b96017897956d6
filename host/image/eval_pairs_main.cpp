// lmhls_eval_pairs: accuracy of the image path of `lmhls refine` on real photos with ground truth, against
// OpenCV's robust estimators run alone on the same matches (issue 4). Used by scripts/eval_real_pairs.sh.
//
//   lmhls_eval_pairs PAIRS_DIR [--threshold PX] [any default can be overridden for experiments]
//
// Pairs (if present under PAIRS_DIR):
//   kusvod2-<name>/<name>A.png, <name>B.png, <name>_pts.txt: rows x1 y1 1 x2 y2 1 flag, flag 1 = hand-annotated
//     true correspondence (image A -> image B). Error of an F: RMS over those of the symmetric epipolar
//     residual sqrt(d1^2 + d2^2) (d1, d2 the point-to-epipolar-line distances in the two images; the core's f_i).
//   fountain-P11/images/0004.jpg, 0005.jpg with gt_dense_cameras/*.camera (Strecha: K; R_file camera-to-world;
//     centre C): R = R_file^T, t = -R C, F_true = K^-T [t_ab]x R_ab K^-1. Error of an F: Zhang's symmetric
//     distance — points drawn uniformly in image 1, partners drawn uniformly on their F_true epipolar segment
//     inside image 2, the mean of the two point-to-line distances under F; the same with the images swapped;
//     the RMS over all points.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>

#include "host/common/errors.hpp"
#include "host/image/pair_pipeline.hpp"

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using lmhls::Match;

namespace {

struct Truth {
  std::vector<Match> annotated;  // Kusvod2
  std::optional<Matrix3d> F_reference;  // Kusvod2's own model, transposed to x_B^T F x_A = 0 (sanity check)
  std::optional<Matrix3d> F_true;  // fountain
  int width2 = 0, height2 = 0, width1 = 0, height1 = 0;
};

struct PairCase {
  std::string name, image1, image2;
  Truth truth;
};

std::vector<Match> read_kusvod_pts(const std::string& path) {
  std::ifstream in(path);
  std::vector<Match> out;
  double x1, y1, w1, x2, y2, w2, flag;
  while (in >> x1 >> y1 >> w1 >> x2 >> y2 >> w2 >> flag)
    if (flag == 1) out.push_back({x1, y1, x2, y2});
  return out;
}

struct StrechaCamera {
  Matrix3d K, R;
  Vector3d t;
  int width = 0, height = 0;
};

StrechaCamera read_strecha(const std::string& path) {
  std::ifstream in(path);
  StrechaCamera c;
  Matrix3d R_file;
  Vector3d C;
  double zero;
  for (int k = 0; k < 9; ++k) in >> c.K(k / 3, k % 3);
  for (int k = 0; k < 3; ++k) in >> zero;
  for (int k = 0; k < 9; ++k) in >> R_file(k / 3, k % 3);
  for (int k = 0; k < 3; ++k) in >> C(k);
  in >> c.width >> c.height;
  if (!in) lmhls::fail(lmhls::ExitCode::kInputMalformed, path + ": not a Strecha .camera file");
  c.R = R_file.transpose();
  c.t = -c.R * C;
  return c;
}

Matrix3d fundamental_between(const StrechaCamera& a, const StrechaCamera& b) {
  const Matrix3d R = b.R * a.R.transpose();
  const Vector3d t = b.t - R * a.t;
  Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return lmhls::canonical_fundamental(b.K.inverse().transpose() * tx * R * a.K.inverse());
}

double line_distance(const Vector3d& l, const Vector3d& x) { return std::abs(l.dot(x)) / l.head<2>().norm(); }

// Zhang's symmetric distance of F to F_true (see the header comment): points in image `from`, partners on
// F_true's lines in image `to`. G maps `from` points to lines in `to`.
void zhang_half(const Matrix3d& F, const Matrix3d& G_true, int w_from, int h_from, int w_to, int h_to,
                std::mt19937_64& rng, int count, std::vector<double>& out) {
  std::uniform_real_distribution<double> ux(0, w_from - 1), uy(0, h_from - 1), u01(0, 1);
  for (int k = 0; k < count;) {
    const Vector3d x(ux(rng), uy(rng), 1);
    const Vector3d l = G_true * x;
    // Segment of l inside [0, w_to-1] x [0, h_to-1]: intersect with the four borders.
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
    // F maps `from` to `to` lines (F itself when from = image 1, F^T otherwise): both distances under F.
    out.push_back(0.5 * (line_distance(F * x, y) + line_distance(F.transpose() * y, x)));
    ++k;
  }
}

double error_of(const Matrix3d& F, const Truth& t) {
  if (t.F_true) {
    std::mt19937_64 rng(12345);
    std::vector<double> d;
    zhang_half(F, *t.F_true, t.width1, t.height1, t.width2, t.height2, rng, 2000, d);
    zhang_half(Matrix3d(F.transpose()), Matrix3d(t.F_true->transpose()), t.width2, t.height2, t.width1, t.height1,
               rng, 2000, d);
    return lmhls::rms(d);
  }
  return lmhls::rms(lmhls::fundamental_residuals_px(F, t.annotated, lmhls::ResidualKind::kSymmetric));
}

std::vector<PairCase> find_pairs(const fs::path& root) {
  std::vector<PairCase> out;
  for (const char* name : {"booksh", "castle"}) {
    const fs::path d = root / (std::string("kusvod2-") + name);
    if (!fs::exists(d / (std::string(name) + "_pts.txt"))) continue;
    PairCase c;
    c.name = std::string("kusvod2-") + name;
    c.image1 = (d / (std::string(name) + "A.png")).string();
    c.image2 = (d / (std::string(name) + "B.png")).string();
    c.truth.annotated = read_kusvod_pts((d / (std::string(name) + "_pts.txt")).string());
    std::ifstream model(d / (std::string(name) + "_model.txt"));
    Matrix3d M;
    for (int k = 0; k < 9; ++k) model >> M(k / 3, k % 3);
    if (model) c.truth.F_reference = Matrix3d(M.transpose());
    out.push_back(c);
  }
  const fs::path f = root / "fountain-P11";
  if (fs::exists(f / "gt_dense_cameras/0004.jpg.camera")) {
    PairCase c;
    c.name = "fountain-P11 (0004-0005)";
    c.image1 = (f / "images/0004.jpg").string();
    c.image2 = (f / "images/0005.jpg").string();
    const StrechaCamera a = read_strecha((f / "gt_dense_cameras/0004.jpg.camera").string());
    const StrechaCamera b = read_strecha((f / "gt_dense_cameras/0005.jpg.camera").string());
    c.truth.F_true = fundamental_between(a, b);
    c.truth.width1 = a.width;
    c.truth.height1 = a.height;
    c.truth.width2 = b.width;
    c.truth.height2 = b.height;
    out.push_back(c);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of lmhls refine on real pairs vs OpenCV's robust estimators"};
  std::string root;
  lmhls::image::PairOptions o;
  std::string init_method = "magsac", loss = "cauchy", refine_on = "inliers";
  double opencv_confidence = 0.999;
  int opencv_iterations = 10000;
  std::vector<double> opencv_thresholds{1.0, 3.0};
  app.add_option("pairs_dir", root, "folder with kusvod2-*/ and fountain-P11/")->required();
  app.add_option("--max-size", o.max_size)->capture_default_str();
  app.add_option("--features", o.max_features)->capture_default_str();
  app.add_option("--ratio", o.match.ratio)->capture_default_str();
  app.add_flag("--mutual", o.match.mutual);
  app.add_option("--init-method", init_method)->capture_default_str();
  app.add_option("--ransac-threshold", o.robust.threshold_px)->capture_default_str();
  app.add_option("--inlier-threshold", o.inlier_threshold_px)->capture_default_str();
  app.add_option("--rounds", o.rounds)->capture_default_str();
  app.add_option("--loss", loss)->capture_default_str();
  app.add_option("--loss-scale", o.refine.loss_scale_px)->capture_default_str();
  app.add_option("--refine-on", refine_on)->capture_default_str();
  app.add_option("--opencv-thresholds", opencv_thresholds, "thresholds (px) at which each OpenCV method runs; "
                 "the table shows each method's best")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    o.robust.method = lmhls::image::parse_init_method(init_method);
    o.refine.loss = lmhls::parse_loss(loss);
    o.refine_set = refine_on == "all" ? lmhls::image::RefineSet::kAll : lmhls::image::RefineSet::kInliers;
    if (!fs::is_directory(root)) {
      std::cout << "eval_real_pairs: " << root << " not found: skipping the real-pair accuracy table\n";
      return 0;
    }
    const std::vector<PairCase> cases = find_pairs(root);
    if (cases.empty()) {
      std::cout << "eval_real_pairs: no known pair under " << root << ": skipping\n";
      return 0;
    }
    const std::vector<lmhls::image::InitMethod> methods{lmhls::image::InitMethod::kRansac,
                                                        lmhls::image::InitMethod::kLmeds,
                                                        lmhls::image::InitMethod::kMagsac,
                                                        lmhls::image::InitMethod::kAccurate};
    std::cout << "Error of F (px): Kusvod2 = RMS symmetric epipolar residual of the annotated correspondences; "
                 "fountain = Zhang's symmetric distance to the true F.\n"
              << "OpenCV columns: the method alone on the same matches, best of thresholds {";
    for (std::size_t k = 0; k < opencv_thresholds.size(); ++k) std::cout << (k ? ", " : "") << opencv_thresholds[k];
    std::cout << "} px (confidence " << opencv_confidence << ", " << opencv_iterations << " iterations).\n\n";
    std::cout << std::left << std::setw(26) << "pair" << std::right << std::setw(8) << "matches" << std::setw(8)
              << "inliers" << std::setw(10) << "ours" << std::setw(10) << "ours-init" << std::setw(10) << "RANSAC"
              << std::setw(10) << "LMEDS" << std::setw(10) << "MAGSAC" << std::setw(10) << "ACCURATE" << std::setw(10)
              << "ours/best" << "\n";
    int failures = 0, better = 0;
    for (const PairCase& c : cases) {
      const lmhls::image::PairResult r = lmhls::image::run_pair(c.image1, c.image2, o);
      const double ours = error_of(r.estimate.F, c.truth);
      const double ours_init = error_of(r.estimate.F_initial, c.truth);
      std::vector<double> errs;
      for (auto m : methods) {
        double best = std::numeric_limits<double>::infinity();
        for (double thr : opencv_thresholds) {
          Matrix3d F;
          if (lmhls::image::opencv_fundamental(r.matches, m, thr, opencv_confidence, opencv_iterations, 0, F, nullptr))
            best = std::min(best, error_of(F, c.truth));
        }
        errs.push_back(best);
      }
      const double best = *std::min_element(errs.begin(), errs.end());
      const double ratio = ours / best;
      failures += ratio > 1.1;
      better += ratio < 1.0;
      std::cout << std::left << std::setw(26) << c.name << std::right << std::setw(8) << r.matches.size()
                << std::setw(8) << r.estimate.inliers << std::fixed << std::setprecision(3) << std::setw(10) << ours
                << std::setw(10) << ours_init;
      for (double e : errs) std::cout << std::setw(10) << e;
      std::cout << std::setw(10) << std::setprecision(2) << ratio << "\n" << std::defaultfloat;
    }
    for (const PairCase& c : cases)
      if (c.truth.F_reference)
        std::cout << "(sanity: the dataset's reference F of " << c.name << " scores "
                  << error_of(*c.truth.F_reference, c.truth) << " px)\n";
    std::cout << "\nours <= 1.1x best OpenCV on " << cases.size() - failures << "/" << cases.size()
              << " pairs; better than the best on " << better << "/" << cases.size() << "\n";
    return failures ? 1 : 0;
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls_eval_pairs: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
}
