#include "host/image/image_command.hpp"

#include <iostream>

#include "host/common/errors.hpp"
#include "host/image/batch.hpp"
#include "host/image/prefaulted_allocator.hpp"

namespace lmhls::image {

void add_image_options(CLI::App* sub, ImageCliOptions& o) {
  PairOptions& p = o.pair;
  o.app = sub;
  sub->add_option("images", o.images,
                  "IMG1 IMG2: refine F straight from an image pair (any format OpenCV reads); the image path "
                  "defaults to --residual sampson --loss cauchy --loss-scale 0.5 (docs/refine_images.md)")
      ->expected(0, 2)
      ->type_name("IMG");
  sub->add_option("--pairs", o.pairs, "batch: file with one 'IMG1 IMG2' per line; one JSON line per pair on stdout");
  sub->add_option("--jobs", o.jobs, "batch: pairs processed in parallel (0: all cores)")->capture_default_str();
  sub->add_option("--max-size", p.max_size, "SIFT on the images downscaled so the longer side is at most PX (0: full resolution; "
                  "why 2048: docs/refine_images.md)")
      ->capture_default_str();
  sub->add_option("--features", p.max_features, "SIFT features kept per image, strongest first (0: no cap)")
      ->capture_default_str();
  sub->add_option("--ratio", p.match.ratio, "Lowe's ratio test threshold")->capture_default_str();
  sub->add_flag("--mutual", p.match.mutual, "keep only mutual (cross-checked) nearest neighbours");
  sub->add_flag("--guided", p.guided,
                "after the refinement, re-match every keypoint within 3 sigma of its epipolar line (at most "
                "--inlier-threshold) and refine again on that set (guided matching)");
  sub->add_flag("--plane-parallax", p.plane_parallax,
                "start from the plane-and-parallax F (DEGENSAC) when it has more support than the estimator's");
  sub->add_flag("--no-rootsift", o.no_rootsift, "match plain SIFT descriptors (L2) instead of RootSIFT (Hellinger)");
  sub->add_option("--init-method", o.init_method, "robust initial F: ransac | lmeds | magsac | accurate")
      ->capture_default_str();
  sub->add_option("--ransac-threshold", p.robust.threshold_px, "robust estimator threshold, pixels")
      ->capture_default_str();
  sub->add_option("--confidence", p.robust.confidence, "robust estimator confidence")->capture_default_str();
  sub->add_option("--seed", p.robust.seed,
                  "robust estimator's random draws: 0 = the default; another value gives other draws of the same "
                  "estimator (for measuring the spread over draws)")
      ->capture_default_str();
  sub->add_option("--draws", p.draws,
                  "independent draws of the robust estimator, each refined; the F with the best MAGSAC++ score "
                  "over all matches is kept")
      ->capture_default_str();
  sub->add_option("--refine-on", o.refine_on,
                  "inliers: refine on the robust inliers; all: on every match (under the robust loss); gated: on the "
                  "matches within --inlier-threshold of the robust F")
      ->capture_default_str();
  sub->add_option("--inlier-threshold", p.inlier_threshold_px,
                  "re-selection after refinement: the refinement's residual (Sampson by default) below this, pixels")
      ->capture_default_str();
  sub->add_option("--rounds", p.rounds, "refine / re-select rounds")->capture_default_str();
  sub->add_option("--matches-out", o.matches_out, "write the inlier matches (x1 y1 x2 y2) to FILE");
  sub->add_option("--draw", o.draw, "write a side-by-side picture with inliers and epipolar lines to FILE.png");
  sub->add_option("--draw-lines", o.draw_lines, "epipolar lines drawn in --draw")->capture_default_str();
}

bool image_mode(const ImageCliOptions& o) { return !o.images.empty() || !o.pairs.empty(); }

PairOptions resolve_pair_options(ImageCliOptions o, const RefineOptions& core) {
  const RefineOptions image_defaults = o.pair.refine;
  o.pair.refine = core;
  const auto given = [&](const char* flag) { return o.app && o.app->count(flag) > 0; };
  if (!given("--loss")) o.pair.refine.loss = image_defaults.loss;
  if (!given("--loss-scale")) o.pair.refine.loss_scale_px = image_defaults.loss_scale_px;
  if (!given("--residual")) o.pair.refine.residual = image_defaults.residual;
  if (o.no_rootsift) o.pair.match.root_sift = false;
  o.pair.robust.method = parse_init_method(o.init_method);
  if (o.refine_on == "inliers")
    o.pair.refine_set = RefineSet::kInliers;
  else if (o.refine_on == "all")
    o.pair.refine_set = RefineSet::kAll;
  else if (o.refine_on == "gated")
    o.pair.refine_set = RefineSet::kGated;
  else
    fail(ExitCode::kUsage, "--refine-on " + o.refine_on + ": unknown (use inliers, all or gated)");
  if (!(o.pair.match.ratio > 0 && o.pair.match.ratio <= 1))
    fail(ExitCode::kUsage, "--ratio " + std::to_string(o.pair.match.ratio) + ": must be in (0, 1]");
  if (!(o.pair.robust.threshold_px > 0) || !(o.pair.inlier_threshold_px > 0))
    fail(ExitCode::kUsage, "--ransac-threshold and --inlier-threshold must be positive");
  if (o.pair.draws < 1 || o.pair.draws > 100)
    fail(ExitCode::kUsage, "--draws " + std::to_string(o.pair.draws) + ": must be in [1, 100]");
  if (o.pair.max_size < 0 || o.pair.max_features < 0)
    fail(ExitCode::kUsage, "--max-size and --features must be >= 0");
  return o.pair;
}

int run_image_command(ImageCliOptions o, const RefineOptions& core, bool json, const std::string& f_out) {
  o.pair = resolve_pair_options(o, core);
  // The CLI owns the process: SIFT's pyramids are prefaulted for the whole command (one pair or a batch).
  const ScopedPrefaultedAllocator prefaulted;

  if (!o.pairs.empty()) {
    if (!o.images.empty()) fail(ExitCode::kUsage, "give either IMG1 IMG2 or --pairs LIST, not both");
    if (!f_out.empty() || !o.matches_out.empty() || !o.draw.empty())
      fail(ExitCode::kUsage, "--out, --matches-out and --draw write one pair's results: not available with --pairs");
    return run_batch(o.pairs, o.jobs, o.pair, std::cout, std::cerr);
  }
  if (o.images.size() != 2) fail(ExitCode::kUsage, "expected two images IMG1 IMG2");
  const OutputOptions outputs{f_out, o.matches_out, o.draw, o.draw_lines};
  check_outputs(outputs);
  const PairResult result = run_pair(o.images[0], o.images[1], o.pair);
  write_outputs(result, outputs);
  if (json)
    std::cout << pair_json(result).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  else
    std::cout << pair_report(result);
  const std::string warning = degenerate_warning(result);
  if (!warning.empty()) {
    std::cerr << "lmhls: " << warning << "\n";
    return static_cast<int>(ExitCode::kDegenerate);
  }
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace lmhls::image
