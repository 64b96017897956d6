#include "host/image/pair_pipeline.hpp"

#include <opencv2/core.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <exception>
#include <sstream>
#include <thread>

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

// Refine -> re-select rounds from F_start on the matches flagged in mask_start; fills the refinement fields
// of e (F, inlier over `matches`, inliers, the objective and the RMS figures) and keeps e.F_initial.
void refine_rounds(const std::vector<Match>& matches, const Eigen::Matrix3d& F_start,
                   const std::vector<char>& mask_start, const PairOptions& o, Estimate& e) {
  RefineOptions ro = o.refine;
  if (o.refine_set == RefineSet::kAll && ro.loss == RobustLoss::kNone) {
    // All matches include the outliers: a least-squares fit would be dragged by them, so default to Cauchy.
    ro.loss = RobustLoss::kCauchy;
    ro.loss_scale_px = o.inlier_threshold_px;
  }
  std::vector<char> mask = mask_start;
  Eigen::Matrix3d F = F_start;
  std::vector<Match> set;  // the last round's
  for (int round = 0; round < std::max(1, o.rounds); ++round) {
    if (round == 0 && o.refine_set == RefineSet::kGated) {
      const std::vector<double> f0 = fundamental_residuals_px(F, matches, o.refine.residual);
      for (std::size_t i = 0; i < f0.size(); ++i) mask[i] = std::isfinite(f0[i]) && f0[i] <= o.inlier_threshold_px;
    }
    set = fit_kernel(o.refine_set == RefineSet::kAll ? matches : select(matches, mask));
    e.refine = refine_fundamental(set, F, ro);
    e.refined_matches = static_cast<int>(set.size());
    e.rounds_run = round + 1;
    F = e.refine.F;
    const std::vector<double> f = fundamental_residuals_px(F, matches, o.refine.residual);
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
  e.objective_start = refine_objective(e.F_initial, set, ro);
  e.F = F;
  e.inlier = mask;
  const std::vector<Match> final_inliers = select(matches, mask);
  e.inliers = static_cast<int>(final_inliers.size());
  e.residual = o.refine.residual;
  // In the residual the refinement minimised (Sampson by default), so that the two are comparable with it.
  const RfmResidual distances[2] = {RfmResidual::kSampson, RfmResidual::kSymmetric};
  for (int d = 0; d < 2; ++d) {
    e.rms_by_distance_initial_px[d] = rms(fundamental_residuals_px(e.F_initial, final_inliers, distances[d]));
    e.rms_by_distance_final_px[d] = rms(fundamental_residuals_px(e.F, final_inliers, distances[d]));
  }
  const int refined = o.refine.residual == RfmResidual::kSampson ? 0 : 1;
  e.rms_initial_px = e.rms_by_distance_initial_px[refined];
  e.rms_final_px = e.rms_by_distance_final_px[refined];
}

// The band of guided matching: 3 sigma of the inliers' distance to their epipolar line in image 2, sigma
// estimated robustly (1.4826 x the median absolute distance: the normal's sigma, unmoved by the tail of the
// generous inlier set), so that it holds 99.7 % of the true matches under Gaussian localisation noise and no
// more; at most the re-selection threshold, which already bounds what can become an inlier.
double guided_band_px(const std::vector<Match>& matches, const Estimate& e, double threshold_px) {
  std::vector<double> d;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!e.inlier[i]) continue;
    const Match& m = matches[i];
    const Eigen::Vector3d l = e.F * Eigen::Vector3d(m.x1, m.y1, 1.0);
    const double n = std::hypot(l.x(), l.y());
    if (n > 0) d.push_back(std::abs(l.x() * m.x2 + l.y() * m.y2 + l.z()) / n);
  }
  if (d.empty()) return threshold_px;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  const double sigma = 1.4826 * d[d.size() / 2];
  return std::min(threshold_px, 3.0 * sigma);
}

// load -> the rest of the pipeline; both run_pair overloads end here.
PairResult run_loaded_pair(PairResult r, const PairOptions& o, Clock::time_point start);

}  // namespace

namespace {

// One draw of the robust estimator (o.robust.seed) and everything after it.
Estimate estimate_one_draw(const std::vector<Match>& matches, const PairOptions& o) {
  Estimate e;
  auto t = Clock::now();
  const RobustResult robust = robust_fundamental(matches, o.robust);
  e.F_initial = robust.F;
  e.inliers_initial = robust.inliers;
  const std::vector<Match> initial_inliers = select(matches, robust.inlier);
  check_not_collinear(initial_inliers, "the " + std::to_string(initial_inliers.size()) + " inlier matches");
  e.homography_fraction = homography_fraction(initial_inliers, o.robust.threshold_px);
  // Is F determined? (degeneracy.hpp: a-contrario tests of F, of a dominant homography and of the parallax
  // off it.) A plane without parallax, or a pure rotation, has a family of Fs: reported, not refined as if
  // unique. A plane with parallax gives DEGENSAC's plane-and-parallax F = [e']x H, which starts the
  // refinement when it has more support than the estimator's F (the estimator's F may fit the plane plus
  // random matches).
  e.scene = analyse_scene(matches, robust.F, o.robust.threshold_px, o.frame);
  const SceneAnalysis& scene = e.scene;
  if (!scene.f_meaningful && !scene.has_plane) {
    std::ostringstream msg;
    msg << "no model is better than chance: the robust F is supported by " << scene.support_f << " of "
        << matches.size() << " matches (NFA 10^" << std::fixed << std::setprecision(1) << scene.log10_nfa_f
        << ") and no homography is meaningful (too few correct matches)";
    fail(ExitCode::kTooFewData, msg.str());
  }
  e.degenerate = scene.degenerate;
  Eigen::Matrix3d F_start = robust.F;
  std::vector<char> mask_start = robust.inlier;
  if (o.plane_parallax && scene.degenerate.empty() && scene.parallax) {
    const auto support = [&](const Eigen::Matrix3d& G, std::vector<char>* mask) {
      const std::vector<double> r = fundamental_residuals_px(G, matches, RfmResidual::kSampson);
      int k = 0;
      if (mask) mask->assign(matches.size(), 0);
      for (std::size_t i = 0; i < r.size(); ++i)
        if (std::isfinite(r[i]) && r[i] <= o.robust.threshold_px) {
          ++k;
          if (mask) (*mask)[i] = 1;
        }
      return k;
    };
    std::vector<char> mask_pp;
    if (support(scene.F_parallax, &mask_pp) > support(robust.F, nullptr) && std::count(mask_pp.begin(), mask_pp.end(), 1) >= 8) {
      F_start = scene.F_parallax;
      mask_start = mask_pp;
      e.start = "plane_parallax";
    }
  }
  e.timings_ms.emplace_back("robust_init", ms_since(t));

  t = Clock::now();
  refine_rounds(matches, F_start, mask_start, o, e);
  e.timings_ms.emplace_back("refine", ms_since(t));
  return e;
}

}  // namespace

// Several draws (o.draws > 1): a RANSAC run ends at the best consensus its own samples found, and a run
// that never drew an all-inlier sample of the true geometry stops at a worse one (measured: 1 draw in 10
// on castle, 26 px against 1 px; docs/refine_images.md). Independent draws fail together with probability
// p^K rather than p. They are compared by the refined F's MAGSAC++ score over all putative matches
// (score_fundamental: a loss marginalised over noise scales up to the estimator's threshold, so it needs
// no inlier set and compares Fs refined on different ones). Draw k uses seed o.robust.seed * draws + k,
// so the draws of different --seed values never overlap, and the first draw of seed 0 is what --draws 1
// gives. A draw that fails (too few inliers, no model) is skipped; when every draw fails, the first one's
// error is reported. Timings are summed over the draws.
Estimate estimate_fundamental(const std::vector<Match>& matches, const PairOptions& o) {
  if (o.draws <= 1) return estimate_one_draw(matches, o);
  std::optional<Estimate> best;
  double best_score = INFINITY;
  std::exception_ptr first_failure;
  std::vector<std::pair<std::string, double>> timings;
  for (int k = 0; k < o.draws; ++k) {
    PairOptions draw = o;
    draw.draws = 1;
    draw.robust.seed = o.robust.seed * static_cast<unsigned>(o.draws) + static_cast<unsigned>(k);
    try {
      Estimate e = estimate_one_draw(matches, draw);
      for (const std::pair<std::string, double>& t : e.timings_ms) {
        auto it = std::find_if(timings.begin(), timings.end(), [&](const auto& x) { return x.first == t.first; });
        if (it == timings.end()) timings.push_back(t); else it->second += t.second;
      }
      const double score = score_fundamental(e.F, matches, o.robust.threshold_px);
      if (!best || score < best_score) {
        best_score = score;
        best = std::move(e);
      }
    } catch (const UserError&) {
      if (!first_failure) first_failure = std::current_exception();
    }
  }
  if (!best) std::rethrow_exception(first_failure);
  best->timings_ms = timings;
  return *best;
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
  PairOptions options = o;
  options.frame = {r.left.width, r.left.height, r.right.width, r.right.height};

  auto t = Clock::now();
  // Both images at once when OpenCV may use more than one thread (a batch of several jobs sets it to 1, and
  // then its pairs already fill the cores). SIFT's Gaussian pyramid is built serially inside OpenCV, so two
  // detections overlap where one alone leaves cores idle. The results do not depend on it: detect_sift
  // orders its output totally. An error of image 1 is reported first, as in the serial order.
  Features f1, f2;
  if (cv::getNumThreads() > 1) {
    std::exception_ptr failed2;
    std::thread second([&] {
      try {
        f2 = detect_sift(r.right, o.max_features, image2);
      } catch (...) {
        failed2 = std::current_exception();
      }
    });
    std::exception_ptr failed1;
    try {
      f1 = detect_sift(r.left, o.max_features, image1);
    } catch (...) {
      failed1 = std::current_exception();
    }
    second.join();
    if (failed1) std::rethrow_exception(failed1);
    if (failed2) std::rethrow_exception(failed2);
  } else {
    f1 = detect_sift(r.left, o.max_features, image1);
    f2 = detect_sift(r.right, o.max_features, image2);
  }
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
    r.estimate = estimate_fundamental(r.matches, options);
  } catch (const UserError& e) {
    throw UserError(e.code(), pair + ": " + e.what());
  }
  for (const auto& step : r.estimate.timings_ms) r.timings_ms.push_back(step);
  r.putative_matches = static_cast<int>(r.matches.size());
  if (o.guided && r.estimate.degenerate.empty()) {
    // Guided matching in a band of 3 sigma of the inliers' line distance (guided_band_px), then the same
    // rounds from the refined F on the new set, which replaces the putative matches. A guided set too small
    // to refine leaves the first result as it is (and no guided_matches in the report).
    t = Clock::now();
    const double band = guided_band_px(r.matches, r.estimate, o.inlier_threshold_px);
    std::vector<Match> guided = guided_matches(f1, f2, r.estimate.F, band, o.match).matches;
    const std::vector<double> f = fundamental_residuals_px(r.estimate.F, guided, o.refine.residual);
    std::vector<char> mask(guided.size(), 0);
    int count = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (std::isfinite(f[i]) && f[i] <= o.inlier_threshold_px) mask[i] = 1, ++count;
    if (count >= 8) {
      try {
        Estimate e = r.estimate;
        refine_rounds(guided, r.estimate.F, mask, options, e);
        r.estimate = std::move(e);
        r.guided_matches = static_cast<int>(guided.size());
        r.matches = std::move(guided);
      } catch (const UserError&) {
        // too few inliers after a round: keep the putative-match result
      }
    }
    r.timings_ms.emplace_back("guided", ms_since(t));
  }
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
  // The sizes SIFT ran at (the size policy, PairOptions::max_size); the coordinates are the file's pixels.
  j["sift_size"] = {{r.left.gray.cols, r.left.gray.rows}, {r.right.gray.cols, r.right.gray.rows}};
  j["matches"] = r.putative_matches;
  if (r.guided_matches >= 0) j["guided_matches"] = r.guided_matches;
  j["inliers_initial"] = e.inliers_initial;
  j["inliers"] = e.inliers;
  j["refined_matches"] = e.refined_matches;
  j["rounds"] = e.rounds_run;
  j["rms_initial_px"] = e.rms_initial_px;
  j["rms_final_px"] = e.rms_final_px;
  j["objective_start"] = e.objective_start;
  j["rms_px"] = {{"sampson", {e.rms_by_distance_initial_px[0], e.rms_by_distance_final_px[0]}},
                 {"symmetric", {e.rms_by_distance_initial_px[1], e.rms_by_distance_final_px[1]}}};
  j["homography_fraction"] = e.homography_fraction;
  j["start"] = e.start;
  const SceneAnalysis& s = e.scene;
  j["scene"] = {{"gate_px", s.gate_px},
                {"support_f", s.support_f},
                {"log10_nfa_f", s.log10_nfa_f},
                {"plane_support", s.support_h},
                {"log10_nfa_plane", s.log10_nfa_h},
                {"off_plane", s.off_plane},
                {"parallax_support", s.support_parallax},
                {"log10_nfa_parallax", s.log10_nfa_parallax},
                {"off_plane_support_f", s.off_plane_support_f},
                {"log10_nfa_off_plane_f", s.log10_nfa_off_plane_f}};
  if (e.degenerate.empty()) {
    j["degenerate"] = nullptr;
  } else {
    // F is one member of a family ([e']x H for any e'): say so in the status; H is the result.
    j["degenerate"] = e.degenerate;
    j["kernel_status"] = j["status"];
    j["status"] = "degenerate";
    std::vector<double> H(9);
    const Eigen::Matrix3d Hn = s.H / s.H(2, 2);
    for (int k = 0; k < 9; ++k) H[k] = Hn(k / 3, k % 3);
    j["H"] = H;
    j["rotation_residual"] = s.rotation_residual;
  }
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
  out << "features    " << r.keypoints1 << " / " << r.keypoints2 << " SIFT keypoints";
  if (r.left.gray.cols != r.left.width || r.right.gray.cols != r.right.width)
    out << " (detected at " << r.left.gray.cols << "x" << r.left.gray.rows << " / " << r.right.gray.cols << "x"
        << r.right.gray.rows << ", --max-size)";
  out << ", " << r.putative_matches << " putative matches";
  if (r.guided_matches >= 0) out << ", " << r.guided_matches << " guided matches in the band of the refined F";
  out << "\n";
  out << "robust init " << e.inliers_initial << " inliers\n";
  out << "refined     " << e.inliers << " inliers after " << e.rounds_run << " round(s); kernel " << e.refine.arch
      << "/" << e.refine.precision << ", status " << e.refine.status << ", " << e.refine.iterations
      << " iterations (case 1: " << e.refine.case1 << ", case 2: " << e.refine.case2 << ") on "
      << e.refined_matches << " matches\n";
  out << "hw model    " << e.refine.hw_model.cycles << " cycles = " << e.refine.hw_model.latency_ms << " ms at "
      << e.refine.hw_model.clock_mhz << " MHz, ~" << e.refine.hw_model.dsp_estimate << " DSP (last kernel run)\n";
  out << "device      " << device_summary(e.refine.hw_model, e.refine.matches) << "\n";
  const RefineResult& lm = e.refine;
  out << "objective   " << std::setprecision(7) << e.objective_start << " -> " << lm.objective_final << std::setprecision(4)
      << " px^2 (robust start -> refined), what the LM minimised: " << objective_description(lm) << " over its "
      << e.refined_matches << " matches\n";
  out << "rms         Sampson " << e.rms_by_distance_initial_px[0] << " -> " << e.rms_by_distance_final_px[0]
      << " px, symmetric epipolar " << e.rms_by_distance_initial_px[1] << " -> " << e.rms_by_distance_final_px[1]
      << " px (robust start -> refined, over the " << e.inliers << " inliers)\n";
  if (!e.degenerate.empty()) {
    const Eigen::Matrix3d Hn = e.scene.H / e.scene.H(2, 2);
    out << "DEGENERATE  " << e.degenerate << " scene: " << e.scene.support_h << " matches fit one homography and "
        << e.scene.support_parallax << " of the " << e.scene.off_plane
        << " off-plane matches share an epipole (not more than chance): F is NOT determined\n";
    out << "H           " << std::setprecision(9);
    for (int k = 0; k < 9; ++k) out << (k ? (k % 3 == 0 ? "\n            " : " ") : "") << Hn(k / 3, k % 3);
    out << "\n(F below is one member of the family [e']x H)\n";
  } else if (e.start != "robust") {
    out << "start       plane-and-parallax F (" << e.scene.support_h << " matches on a plane, "
        << e.scene.support_parallax << " off-plane matches on one epipole)\n";
  }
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

std::string degenerate_warning(const PairResult& r) {
  const Estimate& e = r.estimate;
  if (e.degenerate.empty()) return "";
  std::ostringstream w;
  w << r.image1 << " / " << r.image2 << ": warning: degenerate (" << e.degenerate << "): " << e.scene.support_h
    << " of " << r.matches.size() << " matches fit one homography and the parallax off it is not significant "
    << "(" << e.scene.support_parallax << " of " << e.scene.off_plane
    << " off-plane matches on one epipole): F is not determined; H reported, exit code 6";
  return w.str();
}

void write_outputs(const PairResult& r, const OutputOptions& o) {
  if (!o.f_out.empty() && r.estimate.degenerate.empty())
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
