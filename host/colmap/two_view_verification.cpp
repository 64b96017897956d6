#include "host/colmap/two_view_verification.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>

#include <chrono>
#include <cmath>

#include "host/common/errors.hpp"

namespace lmhls::colmap {
namespace {

std::vector<std::uint32_t> selected(const DbMatches& m, const std::vector<char>& mask) {
  std::vector<std::uint32_t> out;
  for (int i = 0; i < m.size(); ++i)
    if (mask[i]) out.insert(out.end(), {m.idx[2 * i], m.idx[2 * i + 1]});
  return out;
}

// Robust H on `matches` (RANSAC at threshold_px); mask marks its inliers. False if OpenCV finds none.
bool fit_homography(const std::vector<Match>& matches, double threshold_px, Eigen::Matrix3d& H,
                    std::vector<char>& mask) {
  if (matches.size() < 4) return false;
  std::vector<cv::Point2d> a, b;
  for (const Match& m : matches) a.emplace_back(m.x1, m.y1), b.emplace_back(m.x2, m.y2);
  cv::Mat inl;
  cv::setRNGSeed(0);
  const cv::Mat h = cv::findHomography(a, b, cv::RANSAC, threshold_px, inl, 5000, 0.9999);
  if (h.empty()) return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H(r, c) = h.at<double>(r, c);
  mask.assign(matches.size(), 0);
  for (std::size_t i = 0; i < matches.size(); ++i) mask[i] = inl.at<unsigned char>(static_cast<int>(i)) != 0;
  return true;
}

int count(const std::vector<char>& mask) {
  int n = 0;
  for (char c : mask) n += c ? 1 : 0;
  return n;
}

}  // namespace

bool pinhole_part(const DbCamera& c, Eigen::Matrix3d& K) {
  K.setIdentity();
  // Single-focal models: SIMPLE_PINHOLE 0, SIMPLE_RADIAL 2, RADIAL 3, SIMPLE_RADIAL_FISHEYE 8,
  // RADIAL_FISHEYE 9 (fisheye ones are not pinhole: excluded). Two-focal: PINHOLE 1, OPENCV 4, FULL_OPENCV 6.
  if ((c.model == 0 || c.model == 2 || c.model == 3) && c.params.size() >= 3) {
    K(0, 0) = K(1, 1) = c.params[0];
    K(0, 2) = c.params[1];
    K(1, 2) = c.params[2];
    return c.params[0] > 0;
  }
  if ((c.model == 1 || c.model == 4 || c.model == 6) && c.params.size() >= 4) {
    K(0, 0) = c.params[0];
    K(1, 1) = c.params[1];
    K(0, 2) = c.params[2];
    K(1, 2) = c.params[3];
    return c.params[0] > 0 && c.params[1] > 0;
  }
  return false;
}

PairVerification verify_pair(const DbCamera& cam1, const DbImage& im1, const DbCamera& cam2, const DbImage& im2,
                             const DbMatches& dm, const VerifyOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  PairVerification v;
  v.matches = dm.size();
  std::vector<Match> matches(dm.size());
  for (int i = 0; i < dm.size(); ++i) {
    const std::uint32_t a = dm.idx[2 * i], b = dm.idx[2 * i + 1];
    matches[i] = {im1.xy[2 * a], im1.xy[2 * a + 1], im2.xy[2 * b], im2.xy[2 * b + 1]};
  }
  auto done = [&]() {
    v.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return v;
  };
  if (v.matches < std::max(8, o.min_num_inliers)) {
    v.note = std::to_string(v.matches) + " matches, fewer than " + std::to_string(std::max(8, o.min_num_inliers));
    return done();
  }
  image::Estimate e;
  try {
    e = image::estimate_fundamental(matches, o.pair);
  } catch (const UserError& err) {
    v.note = err.what();
    if (err.code() == ExitCode::kDegenerate) {
      // No F, but a homography may explain the pair (a plane seen twice, or a pure rotation).
      Eigen::Matrix3d H;
      std::vector<char> mask;
      if (fit_homography(matches, o.pair.robust.threshold_px, H, mask) && count(mask) >= o.min_num_inliers) {
        v.geometry.config = kPlanarOrPanoramic;
        v.geometry.H = H;
        v.geometry.inliers = selected(dm, mask);
      }
    }
    return done();
  }
  if (!e.degenerate.empty()) {
    // The image path's scene tests (host/image/degeneracy.hpp) found a plane without parallax or a pure
    // rotation: F is not determined. COLMAP's codes for these are PLANAR (4) and PANORAMIC (5), with H.
    v.note = "degenerate scene (" + e.degenerate + "): no unique F";
    Eigen::Matrix3d H;
    std::vector<char> mask;
    if (fit_homography(matches, o.pair.robust.threshold_px, H, mask) && count(mask) >= o.min_num_inliers) {
      v.geometry.config = e.degenerate == "rotation" ? kPanoramic : kPlanar;
      v.geometry.H = H;
      v.geometry.inliers = selected(dm, mask);
    }
    return done();
  }
  v.kernel_iterations = e.refine.iterations;
  v.rms_initial_px = e.rms_initial_px;
  v.rms_final_px = e.rms_final_px;
  if (e.inliers < o.min_num_inliers) {
    v.note = std::to_string(e.inliers) + " inliers, fewer than " + std::to_string(o.min_num_inliers);
    return done();
  }
  TwoViewGeometry& g = v.geometry;
  g.F = e.F;
  g.inliers = selected(dm, e.inlier);
  std::vector<Match> inlier_matches;
  for (int i = 0; i < dm.size(); ++i)
    if (e.inlier[i]) inlier_matches.push_back(matches[i]);

  Eigen::Matrix3d H;
  std::vector<char> hmask;
  const bool has_h = fit_homography(inlier_matches, o.pair.robust.threshold_px, H, hmask);
  if (has_h) g.H = H;
  if (has_h && count(hmask) > o.max_H_inlier_ratio * e.inliers) {
    g.config = kPlanarOrPanoramic;
    return done();
  }
  g.config = kUncalibrated;
  Eigen::Matrix3d K1, K2;
  if (cam1.prior_focal_length && cam2.prior_focal_length && pinhole_part(cam1, K1) && pinhole_part(cam2, K2)) {
    // E = K2^T F K1 with its two non-zero singular values equalised (the nearest essential matrix in the
    // Frobenius norm); its inliers are counted with the same residual and threshold as F's, in pixels, through
    // F_E = K2^-T E K1^-1.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(K2.transpose() * e.F * K1, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const double s = 0.5 * (svd.singularValues()(0) + svd.singularValues()(1));
    Eigen::Matrix3d E = svd.matrixU() * Eigen::Vector3d(s, s, 0).asDiagonal() * svd.matrixV().transpose();
    E /= E.norm();
    const Eigen::Matrix3d FE = K2.inverse().transpose() * E * K1.inverse();
    const std::vector<double> r = fundamental_residuals_px(FE, matches, RfmResidual::kSymmetric);
    int e_inliers = 0;
    for (double x : r) e_inliers += std::isfinite(x) && x <= o.pair.inlier_threshold_px ? 1 : 0;
    if (e_inliers > o.min_E_F_inlier_ratio * e.inliers) {
      g.config = kCalibrated;
      g.E = E;
    }
  }
  return done();
}

}  // namespace lmhls::colmap
