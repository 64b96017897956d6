// The image-pair path of `lmhls refine IMG1 IMG2`: load -> SIFT -> FLANN + ratio test -> robust initial F ->
// LM refinement by the RFM kernel (C-simulation) -> inlier re-selection, with a timing per step, the JSON
// and human reports and the optional outputs (F, inlier matches, picture).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "host/image/degeneracy.hpp"
#include "host/image/features.hpp"
#include "host/image/image_io.hpp"
#include "host/image/robust_init.hpp"
#include "host/rfm/refine.hpp"

namespace lmhls::image {

enum class RefineSet { kInliers, kAll, kGated };

// The image path's refinement defaults (docs/refine_images.md, "What each choice bought"): the Sampson
// residual (the first-order geometric error; the match-file path keeps the seed's symmetric residual) under
// a Cauchy loss at 0.5 px (Sampson pixels; about 1 px of symmetric epipolar distance).
inline RefineOptions image_refine_defaults() {
  RefineOptions o;
  o.residual = RfmResidual::kSampson;
  o.loss = RobustLoss::kCauchy;
  o.loss_scale_px = 0.5;
  return o;
}

// RootSIFT on by default for images (docs/refine_images.md).
inline MatchOptions image_match_defaults() {
  MatchOptions m;
  m.root_sift = true;
  return m;
}

struct PairOptions {
  int max_size = kDefaultMaxImageSide;  // downscale so the longer side is at most this (0: full resolution)
  int max_features = 8000;  // SIFT cap per image (strongest kept; 0: no cap)
  MatchOptions match = image_match_defaults();
  RobustOptions robust;
  ImageFrame frame;  // image sizes for the degeneracy tests (run_pair fills them; 0: the matches' extent)
  // The core's options (--arch, --precision, --residual, --loss, --loss-scale). The image path's defaults are
  // image_refine_defaults() above (the match-file path's loss is none): with the generous re-selection below,
  // the inlier set has a tail the loss should down-weight. Chosen with scripts/eval_real_pairs.sh
  // (docs/refine_images.md).
  RefineOptions refine = image_refine_defaults();
  RefineSet refine_set = RefineSet::kInliers;
  // Inlier re-selection after each refinement: the refinement's residual (refine.residual: Sampson by default,
  // else the symmetric sqrt(d1^2 + d2^2)) below this, in pixels of the original images.
  // 1.5 Sampson px (about 3 px of symmetric distance) with the Cauchy loss: a generous set whose tail the
  // loss down-weights (measured on the real pairs; see docs/refine_images.md).
  double inlier_threshold_px = 1.5;
  int rounds = 2;                  // refine -> re-select rounds (stops early when the inlier set is stable)
  // DEGENSAC: start from the plane-and-parallax F when it has more support than the estimator's. Off by
  // default: on the real pairs it fired on fountain only, and made it worse (docs/refine_images.md).
  bool plane_parallax = false;
  // Guided matching after the refinement (features.hpp, guided_matches): re-match every keypoint within
  // 3 sigma (at most inlier_threshold_px) of its epipolar line under the refined F, then refine again on
  // that set. Off by default: on the real pairs it helped pairs-dev/ and not the pairs outside it
  // (docs/refine_images.md).
  bool guided = false;
  // Independent draws of the robust estimator, each refined; the refined F with the best MAGSAC++ score
  // over all putative matches is kept (pair_pipeline.cpp, estimate_fundamental). Three: a draw that fails
  // with probability p (one in five to ten on the hard real pairs) fails three times with p^3, at the cost
  // of three robust stages (tens of ms, against seconds of SIFT on a 6 MP pair); docs/refine_images.md.
  int draws = 3;
};

// Result of the geometric part (usable on any match set, e.g. by the accuracy tool).
struct Estimate {
  Eigen::Matrix3d F_initial, F;   // robust estimate and refined F (canonical)
  RefineResult refine;            // the last kernel run
  std::vector<char> inlier;       // final inlier flags per putative match
  int inliers_initial = 0, inliers = 0;
  int refined_matches = 0;        // matches handed to the kernel in the last round
  // The last round's objective (refine.objective_final at the refined F) at the robust start F_initial,
  // over the same matches: what all rounds together gained in the figure the LM minimises.
  double objective_start = 0;
  int rounds_run = 0;
  // RMS over the final inliers under F_initial / F of the refinement's residual (`residual`: Sampson by
  // default on the image path, else the symmetric f_i).
  double rms_initial_px = 0, rms_final_px = 0;
  RfmResidual residual = RfmResidual::kSymmetric;
  // The same RMS in both distances, whichever was refined: [Sampson, symmetric epipolar].
  double rms_by_distance_initial_px[2] = {0, 0}, rms_by_distance_final_px[2] = {0, 0};
  double homography_fraction = 0;
  // Degeneracy (degeneracy.hpp): "" when F is determined, else "planar" or "rotation" — then F is only the
  // best of a family and H is the result; the CLI exits with 6 (ExitCode::kDegenerate) after printing.
  std::string degenerate;
  SceneAnalysis scene;
  std::string start = "robust";  // the refinement's start: "robust" (the estimator) or "plane_parallax"
  std::vector<std::pair<std::string, double>> timings_ms;  // robust_init, refine
};

// Robust init + degeneracy tests + refinement + re-selection on putative matches. A planar or rotation scene is
// not an error here: the Estimate says so (degenerate, scene.H). Throws UserError (kTooFewData: no model is
// better than chance, or too few inliers; kDegenerate: collinear points, or no model from the estimator).
Estimate estimate_fundamental(const std::vector<Match>& matches, const PairOptions& options);

struct PairResult {
  std::string image1, image2;
  LoadedImage left, right;  // kept for drawing
  int keypoints1 = 0, keypoints2 = 0;
  std::vector<Match> matches;  // the matches estimate.inlier flags (the guided set when guided), pixels
  int putative_matches = 0;    // matches of the descriptor matching (before any guided matching)
  int guided_matches = -1;     // size of the guided set when it replaced the putative matches, else -1
  Estimate estimate;
  std::vector<std::pair<std::string, double>> timings_ms;  // per step, in pipeline order, plus total
};

// Runs the whole pipeline on two image files. Throws UserError with the class of the failure; messages
// name the input (a file, or "IMG1 / IMG2" for failures of the pair).
PairResult run_pair(const std::string& image1, const std::string& image2, const PairOptions& options);

// The same pipeline on images already in memory (the Python module's arrays): `left` / `right` as
// load_grayscale or prepare_grayscale return them; `name1` / `name2` stand for them in the messages and the
// report. The timings have no "load" step.
PairResult run_pair(LoadedImage left, LoadedImage right, const std::string& name1, const std::string& name2,
                    const PairOptions& options);

// The core's JSON fields (to_json of the last kernel run; F is the final refined F) plus image1, image2,
// keypoints [n1, n2], matches (putative), inliers, inliers_initial, rms_initial_px / rms_final_px (over the
// final inliers), init_method, threshold_px, refined_matches, timings_ms {step: ms}.
nlohmann::json pair_json(const PairResult& result);

// A short human-readable report (several lines, newline-terminated).
std::string pair_report(const PairResult& result);

struct OutputOptions {
  std::string f_out, matches_out, draw;  // empty: not written
  int draw_lines = 12;                   // epipolar lines drawn (a sample of the inliers)
};

// The one-line warning for a degenerate result ("" when F is determined), naming the pair.
std::string degenerate_warning(const PairResult& result);

// Fails early (before the expensive work) if an output path cannot be written.
void check_outputs(const OutputOptions& outputs);
// Writes the requested outputs atomically (temporary file + rename). A degenerate result writes no F file
// (F is not determined); the match file and the picture are still written.
void write_outputs(const PairResult& result, const OutputOptions& outputs);

}  // namespace lmhls::image
