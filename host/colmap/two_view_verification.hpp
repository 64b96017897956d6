// Geometric verification of one image pair for COLMAP: the raw matches of the pair go through lmhls's robust
// initial F and the RFM LM kernel (lmhls::image::estimate_fundamental, the path of `lmhls refine IMG1 IMG2`),
// and the result is classified as COLMAP's own verification would (TwoViewGeometry::EstimateUncalibrated /
// EstimateCalibrated of COLMAP 3.8):
//   - fewer than min_num_inliers matches or inliers: an empty geometry (config UNDEFINED, no inliers), which is
//     what COLMAP's matcher writes for such pairs;
//   - F found: the inliers of the refined F; H is fitted to them (RANSAC at the robust threshold) and if it
//     explains more than max_H_inlier_ratio of them the pair is PLANAR_OR_PANORAMIC, else
//   - CALIBRATED when both cameras carry a focal-length prior, have a pinhole part COLMAP knows, and the
//     essential matrix E = K2^T F K1 (projected onto the essential manifold) keeps more than
//     min_E_F_inlier_ratio of the F inliers; else UNCALIBRATED. E is written for CALIBRATED pairs only
//     (COLMAP writes E = 0 for UNCALIBRATED ones);
//   - F undetermined because one homography explains the matches (estimate_fundamental's planar test) or the
//     points are collinear: H alone, PLANAR_OR_PANORAMIC if it has min_num_inliers inliers.
// qvec / tvec stay zero, as COLMAP's matcher writes them by default (compute_relative_pose = false).
// COLMAP 3.8's mapper reads only the inlier matches and the config (WATERMARK pairs are skipped); it
// re-estimates the relative pose of its initial pair itself. Watermark detection is not done here.
#pragma once

#include <string>

#include "host/colmap/colmap_database.hpp"
#include "host/image/pair_pipeline.hpp"

namespace lmhls::colmap {

struct VerifyOptions {
  // Robust init, kernel options, re-selection threshold, rounds. One draw of the robust estimator per pair
  // (the image path's default is three, docs/refine_images.md): COLMAP's verification draws once per pair,
  // the figures of docs/colmap.md are of one draw, and three would triple the verification time; --draws.
  image::PairOptions pair = [] {
    image::PairOptions p;
    p.draws = 1;
    return p;
  }();
  int min_num_inliers = 15;       // COLMAP's SiftMatching.min_num_inliers default
  double max_H_inlier_ratio = 0.8;    // COLMAP's TwoViewGeometry::Options default
  double min_E_F_inlier_ratio = 0.95; // COLMAP's TwoViewGeometry::Options default
};

struct PairVerification {
  TwoViewGeometry geometry;
  int matches = 0;
  double rms_initial_px = 0, rms_final_px = 0;  // symmetric epipolar residual over the final inliers
  int kernel_iterations = 0;
  std::string note;  // why the pair has no F (empty when it has one)
  double ms = 0;
};

PairVerification verify_pair(const DbCamera& camera1, const DbImage& image1, const DbCamera& camera2,
                             const DbImage& image2, const DbMatches& matches, const VerifyOptions& options);

// K of a camera from its COLMAP parameters, for the models whose parameters begin with the pinhole part
// (f, cx, cy or fx, fy, cx, cy). False for other models.
bool pinhole_part(const DbCamera& camera, Eigen::Matrix3d& K);

}  // namespace lmhls::colmap
