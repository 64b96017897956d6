// In-process checks of the image path's building blocks: the robust stage's inlier-count policy, the
// degeneracy detectors, the downscale coordinate mapping and the renderer's own geometry.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <set>

#include "host/common/errors.hpp"
#include "host/image/degeneracy.hpp"
#include "host/image/features.hpp"
#include "host/image/prefaulted_allocator.hpp"
#include "host/image/pair_pipeline.hpp"
#include "host/image/image_io.hpp"
#include "host/image/robust_init.hpp"
#include "host/rfm/synthetic_two_view.hpp"
#include "image_test_util.hpp"

namespace lmhls::test {
namespace {

ExitCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.code();
  }
  return ExitCode::kOk;
}

TEST(ImageUnits, RendererTruthSatisfiesItsF) {
  // The exact correspondences are projections of scene points, so they satisfy x2^T F_true x1 = 0 up to
  // rounding: residuals of ~1e-9 px, far below anything the pipeline tests rely on.
  const image::PairConfig c = small_config();
  const image::RenderedPair p = image::render_pair(c);
  const std::vector<Match> truth = image::true_correspondences(c, p, 200);
  ASSERT_GE(truth.size(), 150u);
  for (double r : fundamental_residuals_px(p.F_true, truth)) EXPECT_LT(r, 1e-6);
}

TEST(ImageUnits, FewerThanEightInliersIsTooFewData) {
  // Six exact correspondences and two gross outliers: no F has 8 inliers at 1 px.
  const image::PairConfig c = small_config();
  const image::RenderedPair p = image::render_pair(c);
  std::vector<Match> m = image::true_correspondences(c, p, 6);
  ASSERT_EQ(m.size(), 6u);
  m.push_back({10, 10, 390, 290});
  m.push_back({390, 10, 10, 290});
  image::RobustOptions o;
  EXPECT_EQ(code_of([&] { image::robust_fundamental(m, o); }), ExitCode::kTooFewData);
  m.resize(7);
  EXPECT_EQ(code_of([&] { image::robust_fundamental(m, o); }), ExitCode::kTooFewData);
}

// Matches of the synthetic two-view scene with Gaussian noise, a fraction replaced by uniform outliers.
TwoView noisy_two_view(int matches, double noise_px, double outlier_fraction, std::uint64_t seed) {
  TwoViewSpec spec;
  spec.matches = matches;
  spec.noise_px = noise_px;
  spec.outlier_fraction = outlier_fraction;
  spec.seed = seed;
  return make_two_view(spec);
}

TEST(ImageUnits, EverySeedIsADrawOfTheSameEstimatorWithItsMaskInTheCallersOrder) {
  // 300 matches of a non-planar scene with 0.3 px noise, 30 % replaced by uniform outliers. Each seed hands
  // OpenCV's USAC the matches in another order (robust_init.cpp), so the draws differ, yet every draw must
  // find the scene's F and mark, in the caller's order, the matches that fit it: the true inliers (within
  // 3 px of the true F, 10 sigma of the noise), an outlier only where it happens to land in that band.
  const TwoView v = noisy_two_view(300, 0.3, 0.3, 11);
  const std::vector<double> truth_px = fundamental_residuals_px(v.F_true, v.noisy);
  std::vector<Eigen::Matrix3d> draws;
  for (unsigned seed : {0u, 1u, 2u, 3u}) {
    image::RobustOptions o;
    o.seed = seed;
    const image::RobustResult r = image::robust_fundamental(v.noisy, o);
    int marked_far = 0, marked = 0;
    for (std::size_t i = 0; i < v.noisy.size(); ++i) {
      if (!r.inlier[i]) continue;
      ++marked;
      marked_far += truth_px[i] > 3.0;
    }
    EXPECT_GE(marked, 180) << "seed " << seed;  // of ~210 true inliers
    EXPECT_LE(marked_far, 3) << "seed " << seed;
    // The draw's F agrees with the truth on the exact correspondences to well under a pixel.
    double worst = 0;
    for (double d : fundamental_residuals_px(r.F, v.exact)) worst = std::max(worst, d);
    EXPECT_LT(worst, 2.0) << "seed " << seed;
    draws.push_back(r.F);
  }
  // Seed 0 twice is the same draw, to the bit. Other seeds are other draws: on this easy problem they agree
  // on the inliers, but at least one lands on an F that differs from seed 0's beyond the rounding of a
  // reordered sum (relative 1e-6 in the canonical F, against ~1e-14 from the order alone).
  image::RobustOptions o0;
  EXPECT_EQ(image::robust_fundamental(v.noisy, o0).F, draws[0]);
  double largest = 0;
  for (const Eigen::Matrix3d& F : draws) largest = std::max(largest, (F - draws[0]).norm() / draws[0].norm());
  EXPECT_GT(largest, 1e-6);
}

TEST(ImageUnits, SeveralDrawsKeepTheBestScoringRefinedF) {
  // 120 matches, 1 px noise, 45 % outliers: a problem on which single draws differ. With --draws 3 the
  // result must be, to the bit, the draw (seeds 0, 1, 2 of one draw each) whose refined F has the lowest
  // MAGSAC++ score over all matches (here the last, seed 2: keeping the first draw would fail).
  const TwoView v = noisy_two_view(120, 1.0, 0.45, 5);
  image::PairOptions one;
  one.draws = 1;
  double best = INFINITY;
  Eigen::Matrix3d best_F;
  for (unsigned seed : {0u, 1u, 2u}) {
    one.robust.seed = seed;
    const image::Estimate e = image::estimate_fundamental(v.noisy, one);
    const double score = image::score_fundamental(e.F, v.noisy, one.robust.threshold_px);
    if (score < best) {
      best = score;
      best_F = e.F;
    }
  }
  image::PairOptions three;
  three.draws = 3;
  EXPECT_EQ(image::estimate_fundamental(v.noisy, three).F, best_F);
}

TEST(ImageUnits, CollinearPointsAreDegenerate) {
  std::vector<Match> m;
  for (int i = 0; i < 50; ++i) m.push_back({10.0 + 7 * i, 100.0 + 0.3 * (i % 3), 20.0 + 7 * i, 140.0 - 0.02 * i});
  EXPECT_EQ(code_of([&] { image::check_not_collinear(m, "test"); }), ExitCode::kDegenerate);
  for (auto& x : m) x.y1 += 40 * std::sin(x.x1);  // spread image 1 only: image 2 is still a line
  EXPECT_EQ(code_of([&] { image::check_not_collinear(m, "test"); }), ExitCode::kDegenerate);
  for (auto& x : m) x.y2 += 40 * std::cos(x.x2);
  EXPECT_EQ(code_of([&] { image::check_not_collinear(m, "test"); }), ExitCode::kOk);
}

TEST(ImageUnits, HomographyFractionSeparatesPlanarFromNonPlanar) {
  image::PairConfig c = small_config();
  const image::RenderedPair scene = image::render_pair(c);
  const double non_planar = image::homography_fraction(image::true_correspondences(c, scene, 300), 1.0);
  c.planar_only = true;
  const image::RenderedPair plane = image::render_pair(c);
  const double planar = image::homography_fraction(image::true_correspondences(c, plane, 300), 1.0);
  EXPECT_GT(planar, 0.99);       // exact points on one plane: all fit (up to RANSAC's own refit)
  EXPECT_LT(non_planar, 0.95);   // the pipeline's planar threshold
  std::printf("homography fraction: plane %.3f, scene %.3f\n", planar, non_planar);
}

TEST(ImageUnits, RotationResidualTellsRotationFromPlane) {
  // H = K R K^-1 is conjugate to a rotation: residual ~0 (only the focal-length grid step, 1 %, remains).
  // A plane 5 m away seen after 0.5 m of sideways motion gives H = K (R + t n^T / d) K^-1: above the cut
  // (measured 0.035; the residual is about 0.3-0.8 t/d once the focal length absorbs what it can).
  Eigen::Matrix3d K;
  K << 390, 0, 199.5, 0, 390, 149.5, 0, 0, 1;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Matrix3d H_rot = K * R * K.inverse();
  EXPECT_LT(image::rotation_residual(H_rot, 199.5, 149.5, 400), 0.02);
  const Eigen::Matrix3d H_plane =
      K * (R + Eigen::Vector3d(0.5, 0, 0) * Eigen::Vector3d(0, 0, 1).transpose() / 5.0) * K.inverse();
  EXPECT_GT(image::rotation_residual(H_plane, 199.5, 149.5, 400), 0.02);  // the planar/rotation cut
}

TEST(ImageUnits, NfaFallsWithSupportAndRisesWithChance) {
  // 100 matches, 7 fitted exactly: 7 + 3 is chance-level at p = 0.05 (mean 4.65 extra), 7 + 40 is not.
  EXPECT_GT(image::log10_nfa(100, 7, 10, 0.05), 0);
  EXPECT_LT(image::log10_nfa(100, 7, 47, 0.05), 0);
  EXPECT_LT(image::log10_nfa(100, 7, 47, 0.05), image::log10_nfa(100, 7, 30, 0.05));
  EXPECT_LT(image::log10_nfa(100, 7, 30, 0.01), image::log10_nfa(100, 7, 30, 0.05));
}

TEST(ImageUnits, DownscaleMapsCoordinatesBack) {
  ScratchDir dir("units");
  cv::Mat img(300, 400, CV_8UC1, cv::Scalar(0));
  cv::imwrite(dir / "i.png", img);
  const image::LoadedImage full = image::load_grayscale(dir / "i.png", 0);
  EXPECT_EQ(full.scale_x, 1.0);
  const image::LoadedImage half = image::load_grayscale(dir / "i.png", 200);
  EXPECT_EQ(half.gray.cols, 200);
  EXPECT_EQ(half.gray.rows, 150);
  EXPECT_EQ(half.width, 400);
  // Pixel centres: pixel 0 of the half-size image covers file pixels 0 and 1, centre 0.5.
  EXPECT_DOUBLE_EQ(image::to_original(0.0, half.scale_x), 0.5);
  EXPECT_DOUBLE_EQ(image::to_original(199.0, half.scale_x), 398.5);
}

// A 640 x 480 blurred noise texture: SIFT's doubled base level is 1280 x 960 floats, 4.9 MB, above the
// 2 MiB from which the prefaulted allocator maps buffers itself, so the pyramid's levels are its buffers.
image::LoadedImage noise_texture(std::uint64_t seed) {
  image::LoadedImage im;
  im.gray = cv::Mat(480, 640, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(im.gray, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(im.gray, im.gray, cv::Size(0, 0), 1.5);
  im.width = im.gray.cols;
  im.height = im.gray.rows;
  return im;
}

TEST(ImageUnits, PrefaultedBuffersHoldSiftsPyramidAndChangeNoResult) {
  const image::LoadedImage im = noise_texture(7);
  const image::Features plain = image::detect_sift(im, 2000, "texture");
  cv::MatAllocator* const before = cv::Mat::getDefaultAllocator();
  const long mapped0 = image::prefaulted_buffers_mapped();
  image::Features prefaulted;
  {
    const image::ScopedPrefaultedAllocator scope;
    EXPECT_EQ(cv::Mat::getDefaultAllocator(), image::prefaulted_allocator());
    prefaulted = image::detect_sift(im, 2000, "texture");
    // A Mat over the caller's own bytes stays the caller's (not mapped, not freed by the allocator).
    std::vector<float> own(std::size_t(1) << 20);
    const cv::Mat wrapped(1024, 1024, CV_32F, own.data());
    EXPECT_EQ(wrapped.data, reinterpret_cast<uchar*>(own.data()));
  }
  EXPECT_EQ(cv::Mat::getDefaultAllocator(), before);
#if defined(__linux__)
  EXPECT_GT(image::prefaulted_buffers_mapped(), mapped0);
#endif
  EXPECT_EQ(image::prefaulted_bytes_cached(), 0u);  // the last scope closed: nothing kept mapped
  // A large Mat made under the scope keeps OpenCV's dense layout and is freed by its allocator after it.
  cv::Mat big;
  {
    const image::ScopedPrefaultedAllocator scope;
    big = cv::Mat(1200, 1000, CV_32FC3, cv::Scalar(1, 2, 3));
  }
  EXPECT_EQ(big.step[0], 1000u * 12u);
  EXPECT_EQ(big.step[1], 12u);
  EXPECT_TRUE(big.isContinuous());
  EXPECT_EQ(cv::sum(big)[2], 3.0 * 1200 * 1000);
  big.release();
  ASSERT_EQ(prefaulted.points.size(), plain.points.size());
  ASSERT_GT(plain.points.size(), 100u);
  for (std::size_t k = 0; k < plain.points.size(); ++k) EXPECT_EQ(prefaulted.points[k], plain.points[k]) << k;
  EXPECT_EQ(cv::norm(prefaulted.descriptors, plain.descriptors, cv::NORM_INF), 0.0);
}

TEST(ImageUnits, PrefaultedBuffersAreReusedWithinAScope) {
  // A batch's next image of the same size builds a pyramid of the same level sizes: under one scope its
  // buffers come back from the pool (no new mapping), with the same result; the pool is emptied when the
  // scope closes.
  const image::LoadedImage im = noise_texture(11);
  const image::Features plain = image::detect_sift(im, 2000, "texture");
  {
    const image::ScopedPrefaultedAllocator scope;
    const long mapped0 = image::prefaulted_buffers_mapped();
    const image::Features first = image::detect_sift(im, 2000, "texture");
    const long mapped = image::prefaulted_buffers_mapped();
#if defined(__linux__)
    EXPECT_GT(image::prefaulted_bytes_cached(), 0u);
#endif
    const image::Features second = image::detect_sift(im, 2000, "texture");
    // The pool keeps at most the peak of the live bytes, so the buffers released past the peak may be
    // unmapped: most, not all, of the second pyramid comes from the pool.
    const long first_new = mapped - mapped0, second_new = image::prefaulted_buffers_mapped() - mapped;
#if defined(__linux__)
    EXPECT_GT(first_new, 4);
    EXPECT_LE(4 * second_new, first_new) << first_new << " then " << second_new;
#endif
    ASSERT_EQ(second.points.size(), plain.points.size());
    for (std::size_t k = 0; k < plain.points.size(); ++k) EXPECT_EQ(second.points[k], plain.points[k]) << k;
    EXPECT_EQ(cv::norm(second.descriptors, plain.descriptors, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(first.descriptors, plain.descriptors, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(image::prefaulted_bytes_cached(), 0u);
}

TEST(ImageUnits, GuidedMatchingKeepsEveryConsistentPartnerInsideTheBand) {
  // guided_matches under the true F: every match lies within the band of its epipolar line (the band is
  // the search region, so this holds exactly up to the 1e-9 of the line evaluation), and a keypoint of
  // image 2 that a putative match within the band reaches has a guided match too: that partner was its
  // keypoint's nearest neighbour in the whole image, so it is the nearest in the band as well, and the ratio
  // against a second candidate drawn from fewer candidates still passes. Up to 5 % may miss: FLANN's search
  // is approximate (64 leaves), so a putative partner is not always the exact nearest neighbour, and a band
  // with a single keypoint has no second candidate for the ratio test.
  const image::PairConfig c = small_config();
  const image::RenderedPair p = image::render_pair(c);
  const image::Features f1 = image::detect_sift(image::prepare_grayscale(p.left, 0, "left"), 8000, "left");
  const image::Features f2 = image::detect_sift(image::prepare_grayscale(p.right, 0, "right"), 8000, "right");
  const image::MatchOptions o = image::image_match_defaults();
  const std::vector<Match> putative = image::match_features(f1, f2, o).matches;
  const double band = 1.0;
  auto line_distance = [&](const Match& m) {
    const Eigen::Vector3d l = p.F_true * Eigen::Vector3d(m.x1, m.y1, 1);
    return std::abs(l.dot(Eigen::Vector3d(m.x2, m.y2, 1))) / std::hypot(l.x(), l.y());
  };
  std::set<std::pair<double, double>> reached;
  for (const Match& m : putative)
    if (line_distance(m) <= band) reached.insert({m.x2, m.y2});
  const std::vector<Match> guided = image::guided_matches(f1, f2, p.F_true, band, o).matches;
  std::set<std::pair<double, double>> guided_partners;
  for (const Match& m : guided) {
    EXPECT_LE(line_distance(m), band + 1e-9);
    EXPECT_TRUE(guided_partners.insert({m.x2, m.y2}).second) << "a keypoint of image 2 matched twice";
  }
  ASSERT_GE(reached.size(), 50u);
  std::size_t missed = 0;
  for (const auto& q : reached) missed += guided_partners.count(q) ? 0 : 1;
  std::cerr << "guided " << guided.size() << ", putative partners in the band " << reached.size() << ", missed " << missed << "\n";
  EXPECT_LE(missed, reached.size() / 20) << "of " << reached.size();
  EXPECT_GT(guided.size(), reached.size()) << "the band should recover matches the global ratio test lost";
}

}  // namespace
}  // namespace lmhls::test
