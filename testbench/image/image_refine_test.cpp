// End to end: `lmhls refine IMG1 IMG2 --json` on rendered pairs with known cameras (several baselines and
// rotations). The refined F must agree with the true geometry — exact correspondences of the scene lie
// within 1 px of its epipolar lines on average — and lower the loss it minimises below the robust initial F's.
#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

#include "host/image/image_io.hpp"
#include "image_test_util.hpp"

namespace lmhls::test {
namespace {

struct Case {
  const char* name;
  double baseline, yaw, pitch, roll;
  Eigen::Vector3d direction;
  const char* extra_args = "";
};

class RefineRenderedPair : public ::testing::TestWithParam<Case> {};

double line_distance(const Eigen::Vector3d& l, const Eigen::Vector3d& x) { return std::abs(l.dot(x)) / l.head<2>().norm(); }

TEST_P(RefineRenderedPair, RefinedFAgreesWithTrueGeometry) {
  const Case& k = GetParam();
  ScratchDir dir("e2e");
  image::PairConfig c = small_config();
  c.baseline_m = k.baseline;
  c.yaw_deg = k.yaw;
  c.pitch_deg = k.pitch;
  c.roll_deg = k.roll;
  c.baseline_dir = k.direction;
  const image::RenderedPair pair = write_pair(c, dir / "l.png", dir / "r.png");
  const CliRun run = run_lmhls("refine " + (dir / "l.png") + " " + (dir / "r.png") + " --json --out " +
                                   (dir / "F.txt") + " --matches-out " + (dir / "inliers.txt") + " --draw " +
                                   (dir / "pic.png") + " " + k.extra_args,
                               dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  Eigen::Matrix3d F;
  for (int i = 0; i < 9; ++i) F(i / 3, i % 3) = j.at("F").at(i).get<double>();

  // Exact correspondences (not the matches the pipeline used): the distance of each to its refined epipolar
  // line, averaged over both images. 1 px is the bound asked of the image path; SIFT localises to a few tenths of a pixel,
  // so a correct F from hundreds of inliers sits well inside it, while a wrong model is off by many pixels.
  const std::vector<Match> truth = image::true_correspondences(c, pair, 300);
  ASSERT_GE(truth.size(), 200u);
  double sum = 0;
  for (const Match& m : truth) {
    const Eigen::Vector3d x1(m.x1, m.y1, 1), x2(m.x2, m.y2, 1);
    sum += 0.5 * (line_distance(F * x1, x2) + line_distance(F.transpose() * x2, x1));
  }
  const double mean = sum / truth.size();
  EXPECT_LE(mean, 1.0) << k.name;
  std::printf("[ %s ] %d inliers of %d matches; true correspondences %.3f px from the refined lines; "
              "inlier rms %.4f -> %.4f px\n", k.name, j.at("inliers").get<int>(), j.at("matches").get<int>(), mean,
              j.at("rms_initial_px").get<double>(), j.at("rms_final_px").get<double>());

  // The refinement must lower what it minimises: the Cauchy loss (scale 0.5 px, the image path's default) of
  // the Sampson residual over the final inliers, under the refined F against the robust F. (Not the RMS: a
  // Cauchy fit trades a little of the down-weighted tail for the bulk, and the RMS may rise by ~0.5 %.)
  // Relative slack 1e-9: both are sums of the same few hundred terms in double.
  {
    Eigen::Matrix3d F0;
    for (int i = 0; i < 9; ++i) F0(i / 3, i % 3) = j.at("F_initial").at(i).get<double>();
    const std::vector<Match> inl = read_matches_file(dir / "inliers.txt");
    const bool default_loss = std::string(k.extra_args).find("--loss") == std::string::npos &&
                              std::string(k.extra_args).find("--residual") == std::string::npos;
    if (default_loss) {
      auto cauchy = [&](const Eigen::Matrix3d& G) {
        double q = 0;
        for (double r : fundamental_residuals_px(G, inl, RfmResidual::kSampson)) q += 0.25 * std::log1p(r * r / 0.25);
        return q;
      };
      EXPECT_LE(cauchy(F), cauchy(F0) * (1 + 1e-9)) << k.name;
      EXPECT_EQ(j.at("objective").at("loss"), "cauchy") << k.name;
      EXPECT_EQ(j.at("objective").at("residual"), "sampson") << k.name;
    }
    // The report's own figure: the last round's objective at the robust start and at the refined F, over
    // the matches that round refined on (1e-9 slack as above).
    EXPECT_LE(j.at("objective").at("final").get<double>(), j.at("objective_start").get<double>() * (1 + 1e-9)) << k.name;
  }
  EXPECT_GE(j.at("inliers").get<int>(), 50);
  // With --guided the inliers are of the guided set (guided_matches in the band, the inlier mask over it).
  const bool guided = std::string(k.extra_args).find("--guided") != std::string::npos;
  EXPECT_EQ(j.contains("guided_matches"), guided) << k.name;
  EXPECT_LE(j.at("inliers").get<int>(), j.at(guided ? "guided_matches" : "matches").get<int>());
  if (guided) {
    EXPECT_TRUE(j.at("timings_ms").contains("guided"));
  }
  EXPECT_EQ(j.at("keypoints").size(), 2u);
  for (const char* step : {"load", "sift", "match", "robust_init", "refine", "total"})
    EXPECT_TRUE(j.at("timings_ms").contains(step)) << step;

  // The outputs: F.txt equals the JSON F; one line per inlier in the match file; a picture of both views.
  std::ifstream f_file(dir / "F.txt");
  for (int i = 0; i < 9; ++i) {
    double v = 0;
    ASSERT_TRUE(f_file >> v);
    EXPECT_NEAR(v, F(i / 3, i % 3), 1e-15 + 1e-12 * std::abs(F(i / 3, i % 3)));
  }
  const std::vector<Match> written = read_matches_file(dir / "inliers.txt");
  EXPECT_EQ(static_cast<int>(written.size()), j.at("inliers").get<int>());
  const cv::Mat pic = cv::imread(dir / "pic.png");
  EXPECT_GT(pic.cols, 0);
  EXPECT_EQ(pic.cols * c.height, 2 * c.width * pic.rows);  // two views side by side (possibly downscaled)
}

// The size policy (kDefaultMaxImageSide): a pair larger than 2048 px is detected at 2048 px by default and
// at full size with --max-size 0; either way F is in the file's pixels and agrees with the true geometry
// within the 1 px bound of the cases above. The pair is rendered at 1152 x 864 and written enlarged 2x
// (rendering 2304 x 1728 would take most of the test's time): file pixel X shows the rendered point at
// (X - 0.5) / 2, so a true correspondence x of the render is 2 x + 0.5 in the files.
TEST(RefineLargePair, DetectedAtThePolicySizeAndRefinedInTheFilesPixels) {
  ScratchDir dir("large");
  image::PairConfig c;
  c.width = 1152;
  c.height = 864;
  c.focal_px = 1123;
  const image::RenderedPair pair = cached_render_pair(c);
  for (const auto& [view, path] : {std::pair<const cv::Mat*, std::string>{&pair.left, dir / "l.png"},
                                   std::pair<const cv::Mat*, std::string>{&pair.right, dir / "r.png"}}) {
    cv::Mat large;
    cv::resize(*view, large, cv::Size(), 2, 2, cv::INTER_CUBIC);
    ASSERT_TRUE(cv::imwrite(path, large));
  }
  std::vector<Match> truth = image::true_correspondences(c, pair, 300);
  ASSERT_GE(truth.size(), 200u);
  for (Match& m : truth) m = {2 * m.x1 + 0.5, 2 * m.y1 + 0.5, 2 * m.x2 + 0.5, 2 * m.y2 + 0.5};
  const int width = 2 * c.width, height = 2 * c.height;
  for (const auto& [args, side] : {std::pair<std::string, int>{"", image::kDefaultMaxImageSide},
                                   std::pair<std::string, int>{"--max-size 0", width}}) {
    const CliRun run = run_lmhls("refine " + (dir / "l.png") + " " + (dir / "r.png") + " --json " + args, dir);
    ASSERT_EQ(run.code, 0) << run.err;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    const int side_h = static_cast<int>(std::lround(double(height) * side / width));
    EXPECT_EQ(j.at("sift_size"), nlohmann::json({{side, side_h}, {side, side_h}})) << args;
    Eigen::Matrix3d F;
    for (int i = 0; i < 9; ++i) F(i / 3, i % 3) = j.at("F").at(i).get<double>();
    double sum = 0;
    for (const Match& m : truth) {
      const Eigen::Vector3d x1(m.x1, m.y1, 1), x2(m.x2, m.y2, 1);
      sum += 0.5 * (line_distance(F * x1, x2) + line_distance(F.transpose() * x2, x1));
    }
    EXPECT_LE(sum / truth.size(), 1.0) << args;
    std::printf("[ large %s ] SIFT at %dx%d, %d inliers; true correspondences %.3f px from the refined lines\n",
                args.empty() ? "(default)" : args.c_str(), side, side_h, j.at("inliers").get<int>(),
                sum / truth.size());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Baselines, RefineRenderedPair,
    ::testing::Values(Case{"default", 0.5, -4, 1, 2, {1, -0.1, 0.15}},
                      Case{"short_baseline", 0.2, -1, 0, 0, {1, 0, 0}},
                      Case{"forward_motion", 0.6, 3, -2, 5, {0.3, 0.1, 1}},
                      Case{"wide_rotated", 0.9, -10, 3, -8, {1, 0.2, 0.3}},
                      // Downscaled to 240 px (0.6x): keypoints must be mapped back to the file's pixels.
                      Case{"downscaled", 0.5, -4, 1, 2, {1, -0.1, 0.15}, "--max-size 240"},
                      // The other kernel architecture and precision, refined on all matches under Cauchy.
                      Case{"seed_float_all", 0.5, -4, 1, 2, {1, -0.1, 0.15},
                           "--arch seed --precision float --refine-on all --init-method accurate"},
                      // Guided matching after the refinement, then the rounds again on the guided set.
                      Case{"guided", 0.5, -4, 1, 2, {1, -0.1, 0.15}, "--guided"},
                      // Another draw of the robust estimator: the same bound holds for every draw.
                      Case{"other_draw", 0.5, -4, 1, 2, {1, -0.1, 0.15}, "--seed 7"},
                      // One draw of the robust estimator instead of the default three.
                      Case{"one_draw", 0.5, -4, 1, 2, {1, -0.1, 0.15}, "--draws 1"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace lmhls::test
