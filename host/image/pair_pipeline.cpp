#include "host/image/pair_pipeline.hpp"

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/image/draw.hpp"

namespace lmhls::image {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

std::vector<Match> select(const std::vector<Match>& matches, const std::vector<char>& mask) {
  std::vector<Match> out;
  for (std::size_t i = 0; i < matches.size(); ++i)
    if (mask[i]) out.push_back(matches[i]);
  return out;
}

// The kernel holds at most refine_max_matches() matches: beyond that, an evenly strided subset (the matches
// come in image-1 keypoint order, i.e. SIFT's response order, so striding keeps the spatial spread).
std::vector<Match> fit_kernel(const std::vector<Match>& matches) {
  const std::size_t cap = static_cast<std::size_t>(refine_max_matches());
  if (matches.size() <= cap) return matches;
  std::vector<Match> out;
  out.reserve(cap);
  for (std::size_t k = 0; k < cap; ++k) out.push_back(matches[k * matches.size() / cap]);
  return out;
}

// load -> the rest of the pipeline; both run_pair overloads end here.
PairResult run_loaded_pair(PairResult r, const PairOptions& o, Clock::time_point start);

}  // namespace

Estimate estimate_fundamental(const std::vector<Match>& matches, const PairOptions& o) {
  Estimate e;
  auto t = Clock::now();
  const RobustResult robust = robust_fundamental(matches, o.robust);
  e.F_initial = robust.F;
  e.inliers_initial = robust.inliers;
  const std::vector<Match> initial_inliers = select(matches, robust.inlier);
  check_not_collinear(initial_inliers, "the " + std::to_string(initial_inliers.size()) + " inlier matches");
  // A fundamental matrix is not determined when every inlier is explained by one homography (one plane in
  // the scene, or a camera that only rotated): any F compatible with H fits, and the refinement would pick
  // an arbitrary one. H is fitted at the robust stage's threshold (noise level), not the generous
  // re-selection one, so that small but real parallax is not mistaken for a plane.
  e.homography_fraction = homography_fraction(initial_inliers, o.robust.threshold_px);
  if (e.homography_fraction >= o.planar_fraction) {
    std::ostringstream msg;
    msg << std::fixed << std::setprecision(1) << 100 * e.homography_fraction << "% of the "
        << initial_inliers.size()
        << " inlier matches fit one homography (planar scene or pure rotation): F is not determined";
    fail(ExitCode::kDegenerate, msg.str());
  }
  e.timings_ms.emplace_back("robust_init", ms_since(t));

  t = Clock::now();
  RefineOptions ro = o.refine;
  if (o.refine_set == RefineSet::kAll && ro.loss == LossKind::kNone) {
    // All matches include the outliers: a least-squares fit would be dragged by them, so default to Cauchy.
    ro.loss = LossKind::kCauchy;
    ro.loss_scale_px = o.inlier_threshold_px;
  }
  std::vector<char> mask = robust.inlier;
  Eigen::Matrix3d F = robust.F;
  for (int round = 0; round < std::max(1, o.rounds); ++round) {
    const std::vector<Match> set = fit_kernel(o.refine_set == RefineSet::kAll ? matches : select(matches, mask));
    e.refine = refine_fundamental(set, F, ro);
    e.refined_matches = static_cast<int>(set.size());
    e.rounds_run = round + 1;
    F = e.refine.F;
    const std::vector<double> f = fundamental_residuals_px(F, matches, ResidualKind::kSymmetric);
    std::vector<char> next(matches.size(), 0);
    int count = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (std::isfinite(f[i]) && f[i] <= o.inlier_threshold_px) next[i] = 1, ++count;
    if (count < 8)
      fail(ExitCode::kTooFewData, "only " + std::to_string(count) + " of " + std::to_string(matches.size()) +
                                      " matches are inliers of the refined F (need at least 8)");
    const bool stable = next == mask;
    mask = std::move(next);
    if (stable) break;
  }
  e.F = F;
  e.inlier = mask;
  const std::vector<Match> final_inliers = select(matches, mask);
  e.inliers = static_cast<int>(final_inliers.size());
  e.rms_initial_px = rms(fundamental_residuals_px(e.F_initial, final_inliers, ResidualKind::kSymmetric));
  e.rms_final_px = rms(fundamental_residuals_px(e.F, final_inliers, ResidualKind::kSymmetric));
  e.timings_ms.emplace_back("refine", ms_since(t));
  return e;
}

PairResult run_pair(const std::string& image1, const std::string& image2, const PairOptions& o) {
  const auto start = Clock::now();
  PairResult r;
  r.image1 = image1;
  r.image2 = image2;
  r.left = load_grayscale(image1, o.max_size);
  r.right = load_grayscale(image2, o.max_size);
  r.timings_ms.emplace_back("load", ms_since(start));
  return run_loaded_pair(std::move(r), o, start);
}

PairResult run_pair(LoadedImage left, LoadedImage right, const std::string& name1, const std::string& name2,
                    const PairOptions& o) {
  PairResult r;
  r.image1 = name1;
  r.image2 = name2;
  r.left = std::move(left);
  r.right = std::move(right);
  return run_loaded_pair(std::move(r), o, Clock::now());
}

namespace {

PairResult run_loaded_pair(PairResult r, const PairOptions& o, Clock::time_point start) {
  const std::string& image1 = r.image1;
  const std::string& image2 = r.image2;
  if (r.left.gray.size() == r.right.gray.size() && cv::norm(r.left.gray, r.right.gray, cv::NORM_INF) == 0)
    fail(ExitCode::kIdenticalInputs, image1 + " and " + image2 + " are identical images (no epipolar geometry)");

  auto t = Clock::now();
  const Features f1 = detect_sift(r.left, o.max_features, image1);
  const Features f2 = detect_sift(r.right, o.max_features, image2);
  r.keypoints1 = static_cast<int>(f1.points.size());
  r.keypoints2 = static_cast<int>(f2.points.size());
  r.timings_ms.emplace_back("sift", ms_since(t));

  t = Clock::now();
  r.matches = match_features(f1, f2, o.match).matches;
  r.timings_ms.emplace_back("match", ms_since(t));
  const std::string pair = image1 + " / " + image2;
  if (r.matches.size() < 8)
    fail(ExitCode::kTooFewData, pair + ": only " + std::to_string(r.matches.size()) +
                                    " SIFT matches pass the ratio test (need at least 8)");
  // The same view twice (e.g. one photo saved twice with different compression): nearly every match has
  // not moved.
  int still = 0;
  for (const auto& m : r.matches) still += std::hypot(m.x2 - m.x1, m.y2 - m.y1) < 0.5 ? 1 : 0;
  if (still >= 0.9 * r.matches.size())
    fail(ExitCode::kIdenticalInputs, pair + ": the images show the same view (" + std::to_string(still) + " of " +
                                         std::to_string(r.matches.size()) + " matches did not move)");
  try {
    r.estimate = estimate_fundamental(r.matches, o);
  } catch (const UserError& e) {
    throw UserError(e.code(), pair + ": " + e.what());
  }
  for (const auto& step : r.estimate.timings_ms) r.timings_ms.push_back(step);
  r.timings_ms.emplace_back("total", ms_since(start));
  return r;
}

}  // namespace

nlohmann::json pair_json(const PairResult& r) {
  const Estimate& e = r.estimate;
  nlohmann::json j = to_json(e.refine);
  std::vector<double> F(9);
  for (int k = 0; k < 9; ++k) F[k] = e.F(k / 3, k % 3);
  std::vector<double> F0(9);
  for (int k = 0; k < 9; ++k) F0[k] = e.F_initial(k / 3, k % 3);
  j["F"] = F;
  j["F_initial"] = F0;
  j["image1"] = r.image1;
  j["image2"] = r.image2;
  j["keypoints"] = {r.keypoints1, r.keypoints2};
  j["matches"] = r.matches.size();
  j["inliers_initial"] = e.inliers_initial;
  j["inliers"] = e.inliers;
  j["refined_matches"] = e.refined_matches;
  j["rounds"] = e.rounds_run;
  j["rms_initial_px"] = e.rms_initial_px;
  j["rms_final_px"] = e.rms_final_px;
  j["homography_fraction"] = e.homography_fraction;
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [step, ms] : r.timings_ms) timings[step] = ms;
  j["timings_ms"] = timings;
  return j;
}

std::string pair_report(const PairResult& r) {
  const Estimate& e = r.estimate;
  std::ostringstream out;
  out << std::setprecision(4);
  out << "images      " << r.image1 << " (" << r.left.width << "x" << r.left.height << "), " << r.image2 << " ("
      << r.right.width << "x" << r.right.height << ")\n";
  out << "features    " << r.keypoints1 << " / " << r.keypoints2 << " SIFT keypoints, " << r.matches.size()
      << " putative matches\n";
  out << "robust init " << e.inliers_initial << " inliers\n";
  out << "refined     " << e.inliers << " inliers after " << e.rounds_run << " round(s); kernel " << e.refine.arch
      << "/" << e.refine.precision << ", status " << e.refine.status << ", " << e.refine.iterations
      << " iterations (case 1: " << e.refine.case1 << ", case 2: " << e.refine.case2 << ") on "
      << e.refined_matches << " matches\n";
  out << "hw model    " << e.refine.hw_model.cycles << " cycles = " << e.refine.hw_model.latency_ms << " ms at "
      << e.refine.hw_model.clock_mhz << " MHz, ~" << e.refine.hw_model.dsp_estimate << " DSP (last kernel run)\n";
  out << "rms         " << e.rms_initial_px << " px initial -> " << e.rms_final_px
      << " px refined (symmetric epipolar distance over the " << e.inliers << " inliers)\n";
  out << "F           " << std::setprecision(9);
  for (int k = 0; k < 9; ++k) out << (k ? (k % 3 == 0 ? "\n            " : " ") : "") << e.F(k / 3, k % 3);
  out << "\ntimings ms  " << std::fixed << std::setprecision(1);
  for (std::size_t k = 0; k < r.timings_ms.size(); ++k)
    out << (k ? ", " : "") << r.timings_ms[k].first << " " << r.timings_ms[k].second;
  out << "\n";
  return out.str();
}

void check_outputs(const OutputOptions& o) {
  for (const std::string* p : {&o.f_out, &o.matches_out, &o.draw})
    if (!p->empty()) check_output_writable(*p);
}

void write_outputs(const PairResult& r, const OutputOptions& o) {
  if (!o.f_out.empty())
    write_file_atomically(o.f_out, [&](std::ostream& out) {
      out << std::setprecision(17);
      for (int row = 0; row < 3; ++row)
        out << r.estimate.F(row, 0) << " " << r.estimate.F(row, 1) << " " << r.estimate.F(row, 2) << "\n";
    });
  if (!o.matches_out.empty())
    write_file_atomically(o.matches_out, [&](std::ostream& out) {
      out << "# inlier matches of " << r.image1 << " -> " << r.image2 << ": x1 y1 x2 y2 (pixels)\n"
          << std::setprecision(10);
      for (std::size_t i = 0; i < r.matches.size(); ++i)
        if (r.estimate.inlier[i])
          out << r.matches[i].x1 << " " << r.matches[i].y1 << " " << r.matches[i].x2 << " " << r.matches[i].y2 << "\n";
    });
  if (!o.draw.empty()) write_epipolar_picture(o.draw, r, o.draw_lines);
}

}  // namespace lmhls::image
