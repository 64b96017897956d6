// Kinds of scene, end to end through `lmhls refine IMG1 IMG2 --json` on rendered pairs with known cameras:
// a dominant plane with a few off-plane points (F determined, by the parallax) and with none (reported as
// planar, with H, exit 6), a pure rotation (reported as rotation), few matches, a wide baseline and a repeated
// texture (F within the bound below of the true one).
//
// Bound on a determined F: the mean distance of exact scene correspondences (renderer, not the pipeline's
// matches) to the refined epipolar lines, averaged over both images, must be below 1 px. SIFT localises these
// renderings (3x3 supersampled, 1 grey level of noise) to sigma ~0.3 px; an F fitted to N >= 30 inliers has an
// epipolar-line error of about sigma sqrt(7 / N) at the data, up to ~3x that where it extrapolates, i.e.
// <= 0.3 * 0.48 * 3 ~ 0.45 px: 1 px leaves a factor 2 of margin, while an F from a wrong model or a wrong
// basin is off by several pixels.
#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

#include "host/common/errors.hpp"
#include "image_test_util.hpp"

namespace lmhls::test {
namespace {

double line_distance(const Eigen::Vector3d& l, const Eigen::Vector3d& x) {
  return std::abs(l.dot(x)) / l.head<2>().norm();
}

struct Outcome {
  CliRun run;
  nlohmann::json json;
  image::RenderedPair pair;
};

Outcome refine_rendered(const image::PairConfig& c, const ScratchDir& dir, const std::string& extra = "") {
  Outcome o;
  o.pair = write_pair(c, dir / "l.png", dir / "r.png");
  o.run = run_lmhls("refine " + (dir / "l.png") + " " + (dir / "r.png") + " --json --out " + (dir / "F.txt") + " " +
                        extra,
                    dir);
  o.json = nlohmann::json::parse(o.run.out, nullptr, false);
  return o;
}

Eigen::Matrix3d matrix(const nlohmann::json& a) {
  Eigen::Matrix3d M;
  for (int k = 0; k < 9; ++k) M(k / 3, k % 3) = a.at(k).get<double>();
  return M;
}

double mean_line_distance(const Eigen::Matrix3d& F, const std::vector<Match>& truth) {
  double sum = 0;
  for (const Match& m : truth) {
    const Eigen::Vector3d x1(m.x1, m.y1, 1), x2(m.x2, m.y2, 1);
    sum += 0.5 * (line_distance(F * x1, x2) + line_distance(F.transpose() * x2, x1));
  }
  return sum / truth.size();
}

void expect_determined_f(const image::PairConfig& c, const Outcome& o, const char* name) {
  ASSERT_EQ(o.run.code, 0) << o.run.err;
  ASSERT_TRUE(o.json.is_object());
  EXPECT_TRUE(o.json.at("degenerate").is_null()) << o.run.out;
  EXPECT_NE(o.json.at("status").get<std::string>(), "degenerate");
  const std::vector<Match> truth = image::true_correspondences(c, o.pair, 300);
  ASSERT_GE(truth.size(), 100u);
  const double mean = mean_line_distance(matrix(o.json.at("F")), truth);
  std::printf("[ %s ] %d matches, %d inliers; true correspondences %.3f px from the refined lines\n", name,
              o.json.at("matches").get<int>(), o.json.at("inliers").get<int>(), mean);
  EXPECT_LE(mean, 1.0) << name;
}

TEST(ImageScenes, PlaneWithoutParallaxIsReportedPlanarWithItsHomography) {
  ScratchDir dir("scenes");
  image::PairConfig c = small_config();
  c.planar_only = true;
  const Outcome o = refine_rendered(c, dir);
  EXPECT_EQ(o.run.code, static_cast<int>(ExitCode::kDegenerate)) << o.run.err;
  ASSERT_TRUE(o.json.is_object()) << o.run.out;
  EXPECT_EQ(o.json.at("degenerate").get<std::string>(), "planar");
  EXPECT_EQ(o.json.at("status").get<std::string>(), "degenerate");
  // One warning line naming the pair and the class.
  EXPECT_EQ(std::count(o.run.err.begin(), o.run.err.end(), '\n'), 1) << o.run.err;
  EXPECT_NE(o.run.err.find("warning: degenerate (planar)"), std::string::npos) << o.run.err;
  EXPECT_NE(o.run.err.find(dir / "l.png"), std::string::npos) << o.run.err;
  // F is not determined: no F file. The reported H maps exact correspondences of the wall within 1 px (the
  // robust H of hundreds of sub-pixel matches is far better than that; a wrong H is off by tens of px).
  EXPECT_FALSE(std::filesystem::exists(dir / "F.txt"));
  const Eigen::Matrix3d H = matrix(o.json.at("H"));
  const std::vector<Match> truth = image::true_correspondences(c, o.pair, 200);
  ASSERT_GE(truth.size(), 100u);
  double worst = 0;
  for (const Match& m : truth) {
    const Eigen::Vector3d y = H * Eigen::Vector3d(m.x1, m.y1, 1);
    worst = std::max(worst, std::hypot(y.x() / y.z() - m.x2, y.y() / y.z() - m.y2));
  }
  EXPECT_LT(worst, 1.0);
  std::printf("planar: H transfer error of the true correspondences <= %.3f px; rotation residual %.3f\n", worst,
              o.json.at("rotation_residual").get<double>());
}

TEST(ImageScenes, PlaneWithAFewOffPlanePointsDeterminesF) {
  // The same wall with a small box in front of it: a few per cent of the matches carry parallax, which is
  // enough for F (the planar report must not fire).
  ScratchDir dir("scenes");
  image::PairConfig c = small_config();
  c.planar_only = true;
  c.planar_with_box = true;
  const Outcome o = refine_rendered(c, dir);
  expect_determined_f(c, o, "plane_and_box");
  const nlohmann::json& s = o.json.at("scene");
  EXPECT_LT(s.at("log10_nfa_parallax").get<double>(), 0);
  std::printf("plane_and_box: %d on the plane, %d off it on one epipole\n", s.at("plane_support").get<int>(),
              s.at("parallax_support").get<int>());
}

TEST(ImageScenes, PlaneWithParallaxAlsoFromThePlaneAndParallaxStart) {
  // DEGENSAC's start (--plane-parallax) must give a correct F on the same scene.
  ScratchDir dir("scenes");
  image::PairConfig c = small_config();
  c.planar_only = true;
  c.planar_with_box = true;
  expect_determined_f(c, refine_rendered(c, dir, "--plane-parallax"), "plane_and_box_degensac");
}

TEST(ImageScenes, PureRotationIsReportedAsRotation) {
  // Camera 2 only rotates (no baseline): every match fits H = K R K^-1, whatever its depth.
  ScratchDir dir("scenes");
  image::PairConfig c = small_config();
  c.baseline_m = 0;
  c.yaw_deg = -5;
  c.pitch_deg = 2;
  c.roll_deg = 3;
  const Outcome o = refine_rendered(c, dir);
  EXPECT_EQ(o.run.code, static_cast<int>(ExitCode::kDegenerate)) << o.run.err;
  ASSERT_TRUE(o.json.is_object()) << o.run.out;
  EXPECT_EQ(o.json.at("degenerate").get<std::string>(), "rotation");
  // H is K R K^-1 of the true cameras (scaled to H22 = 1): entries within 1e-2 of it, relative to its norm
  // (a few hundred sub-pixel matches pin H far better; the test only has to tell it from a plane's H).
  Eigen::Matrix3d H_true = o.pair.camera2.K * o.pair.camera2.R * o.pair.camera1.K.inverse();
  H_true /= H_true(2, 2);
  const Eigen::Matrix3d H = matrix(o.json.at("H"));
  EXPECT_LT((H - H_true).norm() / H_true.norm(), 1e-2) << H << "\n" << H_true;
}

TEST(ImageScenes, FewMatches) {
  // 120 SIFT features per image: a few dozen matches.
  ScratchDir dir("scenes");
  const image::PairConfig c = small_config();
  const Outcome o = refine_rendered(c, dir, "--features 120");
  expect_determined_f(c, o, "few_matches");
  EXPECT_LE(o.json.at("matches").get<int>(), 120);
}

TEST(ImageScenes, WideBaseline) {
  // 1.4 m baseline with 14 degrees of yaw: strong perspective change between the views.
  ScratchDir dir("scenes");
  image::PairConfig c = small_config();
  c.baseline_m = 1.4;
  c.baseline_dir = Eigen::Vector3d(1, -0.05, 0.2);
  c.yaw_deg = -14;
  c.pitch_deg = 2;
  c.roll_deg = 3;
  expect_determined_f(c, refine_rendered(c, dir), "wide_baseline");
}

TEST(ImageScenes, RepeatedTexture) {
  // Every surface repeats its pattern every 0.6 m: many descriptors have look-alikes (ratio-test and
  // outlier pressure).
  ScratchDir dir("scenes");
  image::PairConfig c = small_config();
  c.texture_period_m = 0.6;
  expect_determined_f(c, refine_rendered(c, dir), "repeated_texture");
}

}  // namespace
}  // namespace lmhls::test
