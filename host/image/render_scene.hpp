// Deterministic renderer of a textured, non-planar scene seen by two pinhole cameras, so that the true
// fundamental matrix of the pair is known exactly. Used for the bundled sample pair (data/sample_pair/) and by
// the image-pipeline tests, which render their pairs in-process.
//
// Scene (camera-1 frame: x right, y down, z forward, metres): a ground plane 1 m below the camera, a back
// wall at z = 9, a box standing on the ground and a slanted panel on the left; every face carries its own
// procedural texture (value noise plus random discs and squares) so SIFT finds many distinctive blobs.
// Textures are functions of surface coordinates in metres, so both views see the same pattern; all
// randomness comes from an integer hash, so the output is bit-identical on every machine.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "host/rfm/refine.hpp"

namespace lmhls::image {

// x_image ~ K (R X + t) for a world point X (the world frame is camera 1's).
struct PinholeCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
};

struct PairConfig {
  int width = 640, height = 480;
  double focal_px = 620;
  // Camera 2 relative to camera 1: centre moved by `baseline_m` along a direction `baseline_dir` (camera-1
  // frame, normalised internally), then rotated by yaw (about y), pitch (about x) and roll (about z), in degrees.
  double baseline_m = 0.5;
  Eigen::Vector3d baseline_dir = Eigen::Vector3d(1.0, -0.1, 0.15);
  double yaw_deg = -4.0, pitch_deg = 1.0, roll_deg = 2.0;
  bool planar_only = false;  // only the back wall, filling the view: a degenerate (homography) pair
  // With planar_only: also a small box (0.8 m cube, 2.5 m in front of the wall) in the middle of the view, so
  // that a few matches carry parallax off the dominant plane.
  bool planar_with_box = false;
  // Texture coordinates wrapped to this period (metres; 0: no repetition): a repeated pattern, so that many
  // SIFT descriptors have look-alikes elsewhere in the image.
  double texture_period_m = 0;
  std::uint32_t texture_seed = 1;
  double noise_grey = 1.0;  // std of additive per-pixel sensor noise, grey levels (deterministic hash noise)
};

struct RenderedPair {
  cv::Mat left, right;  // CV_8UC1, width x height
  PinholeCamera camera1, camera2;
  Eigen::Matrix3d F_true;  // x2^T F x1 = 0, canonical (unit Frobenius norm, largest entry positive)
};

RenderedPair render_pair(const PairConfig& config);

// The cameras and F of render_pair(config), without the images (cheap: no rendering).
RenderedPair pair_geometry(const PairConfig& config);

// F of the pair: K2^-T [t]x R K1^-1 with camera 1 at the world origin.
Eigen::Matrix3d fundamental_from_cameras(const PinholeCamera& c1, const PinholeCamera& c2);

// Exact correspondences: `count` pixels on a jittered grid of image 1 whose 3D point is visible in both views
// (not occluded, inside image 2), projected into image 2. Deterministic.
std::vector<Match> true_correspondences(const PairConfig& config, const RenderedPair& pair, int count);

// The scene of render_pair (same config: seed, planar_only, size, noise) seen by any camera; `view` selects the
// sensor-noise pattern. Used by the N-view renderer of the COLMAP tests (host/colmap/render_views.hpp).
cv::Mat render_scene_view(const PairConfig& config, const PinholeCamera& camera, std::uint32_t view);

}  // namespace lmhls::image
