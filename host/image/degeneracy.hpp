// Scenes without a unique fundamental matrix, for the image path of `lmhls refine`: one plane (or a camera
// that only rotated) explains the matches, and F is then any [e']x H. Three a-contrario tests decide
// (a model is meaningful when the expected number of equally good models in random matches, its NFA, is
// below 1; Moisan & Stival 2004 use the same criterion for F):
//   1. F: is the support of the robust F (matches within t of their epipolar line in image 2) more than 7
//      points fitted exactly plus chance?
//   2. H: is the support of the best homography (matches within t of H x in image 2) more than 4 + chance?
//   3. parallax (DEGENSAC's plane-and-parallax, Chum et al. 2005): given H, F = [e']x H has two degrees of
//      freedom, the epipole e'; every match clearly off the plane is a line through Hx and x' that must pass
//      through e'. Is the best e' (from pairs of off-plane matches) supported by more of them than chance? Or,
//      failing that, does the robust F explain more of the off-plane matches than 7 fitted points plus chance?
// A plane without significant parallax is reported as degenerate: "rotation" when H is, for some focal
// length, conjugate to a rotation (H = K R K^-1 with the principal point at the image centre), else "planar".
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "host/rfm/refine.hpp"

namespace lmhls::image {

// Image-2 extent (for the chance probabilities) and the principal-point guess of the rotation test.
// Zero sizes: the bounding box of the matches.
struct ImageFrame {
  int width1 = 0, height1 = 0, width2 = 0, height2 = 0;
};

struct SceneAnalysis {
  double gate_px = 0;          // t: the support gate (image-2 pixels)
  int support_f = 0;           // matches within t of their epipolar line under the robust F
  double log10_nfa_f = 0;
  bool f_meaningful = false;
  bool has_plane = false;      // a meaningful homography exists
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  int support_h = 0;
  double log10_nfa_h = 0;
  int off_plane = 0;           // matches farther than 2t from H x: the candidates for parallax
  int support_parallax = 0;    // off-plane matches consistent with the best epipole
  double log10_nfa_parallax = 0;
  int off_plane_support_f = 0;  // off-plane matches within t of the robust F's epipolar lines
  double log10_nfa_off_plane_f = 0;
  bool parallax = false;       // the off-plane support (of the best epipole, or of the robust F) is meaningful
  Eigen::Matrix3d F_parallax = Eigen::Matrix3d::Zero();  // [e']x H for the best epipole (when off_plane >= 2)
  double rotation_residual = 0;  // min over f of ||M^T M - I||_F, M = K^-1 H K scaled to det 1
  std::string degenerate;      // "" (F determined), "planar" or "rotation"
};

// Runs the three tests on the putative matches with the robust F. threshold_px is the robust stage's noise
// threshold; the gate is twice it.
SceneAnalysis analyse_scene(const std::vector<Match>& matches, const Eigen::Matrix3d& F, double threshold_px,
                            const ImageFrame& frame);

// log10 of the number of false alarms of a model fitted exactly to `sample` of n matches whose remaining
// support is k (sample included), each random match being in the support with probability p.
double log10_nfa(int n, int sample, int k, double p);

// ||M^T M - I||_F minimised over the focal length, M = K^-1 H K / cbrt(det), K = [f 0 cx; 0 f cy; 0 0 1]:
// 0 for a pure rotation seen by one camera.
double rotation_residual(const Eigen::Matrix3d& H, double cx, double cy, double size);

}  // namespace lmhls::image
