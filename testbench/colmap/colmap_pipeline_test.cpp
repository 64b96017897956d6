// The COLMAP pipeline with lmhls as its two-view verification and bundle adjuster, on six rendered views with
// known cameras (host/colmap/render_views.hpp): colmap feature_extractor -> exhaustive_matcher ->
// lmhls colmap verify -> colmap mapper, then lmhls ba --colmap-model against colmap bundle_adjuster; and the
// databases verify must refuse without touching them. Needs the `colmap` binary (registered only when found).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>
#include <set>

#include "host/ba/bal_problem.hpp"
#include "host/colmap/colmap_ba.hpp"
#include "host/colmap/colmap_database.hpp"
#include "host/colmap/colmap_model.hpp"
#include "host/colmap/pose_evaluation.hpp"
#include "host/colmap/render_views.hpp"
#include "host/rfm/refine.hpp"
#include "testbench/colmap/colmap_test_util.hpp"

namespace lmhls::colmap {
namespace {

namespace fs = std::filesystem;
using testing::lmhls_binary;
using testing::CmdResult;
using testing::run;
using testing::slurp;
using testing::temp_dir;

const std::string kColmap = std::string("QT_QPA_PLATFORM=offscreen ") + LMHLS_COLMAP;

// COLMAP logs through glog, which writes colmap.INFO and colmap.*.log.INFO.* files into $TMPDIR unless told
// to log to stderr; its own option --log_to_stderr (default 0) overrides glog's GLOG_logtostderr, so it is
// passed to every command (the ctest colmap.leaves_no_files holds this).
std::string colmap(const std::string& args) { return kColmap + " " + args + " --log_to_stderr 1"; }

// The six views of the default ViewsConfig: 640x480, f = 560 px, centres spread over 2.4 m at ~6.5 m.
constexpr double kArcWidth = 2.4;

// Camera centres after the similarity alignment: within 1 % of the 2.4 m arc (24 mm). Derivation: COLMAP
// estimates a focal length per image (RADIAL cameras), and a relative focal error df/f moves a camera along
// its axis by Z df/f; 24 mm at the 6.5 m viewing distance is a focal error of 0.37 % (2 px of 560). A
// mis-registered image or a wrong scale is off by decimetres. Measured: 1-3 mm.
constexpr double kPositionTolerance = 0.01 * kArcWidth;
// Rotations: 0.2 degrees = 2 px of angle at f = 560 px (atan(2 / 560)); measured: 0.01-0.04 degrees.
constexpr double kRotationToleranceDeg = 0.2;
// lmhls ba against colmap bundle_adjuster: both minimise the same sum of squares over the same parameters
// (RADIAL cameras: f, k1, k2 per image, principal point fixed). lmhls stops when a step lowers the cost by
// less than 1e-6 of it (Ceres's default function tolerance); COLMAP runs up to 100 iterations with zero
// tolerances. A cost within 1e-6 of the minimum moves the mean error by ~1e-6 relative; 1e-4 leaves room for
// the different stopping points without hiding a worse minimum.
constexpr double kReprojectionSlack = 1e-4;

class ColmapPipeline : public ::testing::Test {};

// The model with one camera for every image (the first image's camera), started at the per-image cameras'
// median of each parameter: what a user who knows the images come from one camera would start from. The
// mapper calibrates each image alone, and when one image's camera is poorly constrained its parameters,
// applied to the other images' points, can start the shared problem far from any optimum (a cost of 1e24
// from the first image's OPENCV camera in one run); the median is not moved by one such camera.
Model one_camera_for_all(const Model& model) {
  Model shared = model;
  const std::uint32_t first_camera = shared.images.begin()->second.camera_id;
  ModelCamera& one = shared.cameras.at(first_camera);
  for (std::size_t q = 0; q < one.params.size(); ++q) {
    std::vector<double> values;
    for (const auto& [id, c] : model.cameras) values.push_back(c.params[q]);
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    one.params[q] = values[values.size() / 2];
  }
  for (auto& [id, im] : shared.images) im.camera_id = first_camera;
  for (auto it = shared.cameras.begin(); it != shared.cameras.end();)
    it = it->first == first_camera ? std::next(it) : shared.cameras.erase(it);
  return shared;
}

TEST_F(ColmapPipeline, VerifyMapAndAdjust) {
  const std::string dir = temp_dir("pipeline");
  const std::string images = dir + "/images", cams = dir + "/cameras", db = dir + "/database.db";
  fs::create_directories(images);
  fs::create_directories(cams);
  const ViewsConfig config;
  write_views(images, cams, config, render_views(config));

  // COLMAP's own extraction and matching (its matcher also verifies; lmhls then replaces that verification).
  CmdResult r = run(colmap("feature_extractor --database_path " + db + " --image_path " + images +
                     " --ImageReader.camera_model RADIAL --SiftExtraction.use_gpu 0 --SiftExtraction.num_threads 2"
                     " --SiftExtraction.max_num_features 2000"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(colmap("exhaustive_matcher --database_path " + db + " --SiftMatching.use_gpu 0 --SiftMatching.num_threads 2"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<std::int64_t, TwoViewGeometry> colmap_geometries;
  {
    Database d(db);
    colmap_geometries = d.read_two_view_geometries();
  }

  // A failure in the middle of the write transaction (injected after 7 of 15 rows) leaves the database as
  // it was, byte for byte.
  {
    const std::string before = slurp(db);
    r = run(std::string(LMHLS_WITH_FAULTS) + " fail-after 7 colmap verify --database " + db + " --jobs 2", dir);
    EXPECT_EQ(r.code, 7) << r.err;
    EXPECT_NE(r.err.find("injected failure"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(db), before) << "a failed verify changed the database";
    Database d(db);
    const auto rows = d.read_two_view_geometries();
    for (const auto& [id, g] : colmap_geometries) EXPECT_EQ(rows.at(id).F, g.F) << "row " << id << " changed";
  }
  // Killed in the middle of the transaction (SIGKILL after 7 rows, nothing cleans up): COLMAP's databases are
  // in WAL mode, so the database file is untouched and the uncommitted frames are discarded on the next open.
  {
    const std::string before = slurp(db);
    r = run(std::string(LMHLS_WITH_FAULTS) + " kill-after 7 colmap verify --database " + db + " --quiet", dir);
    EXPECT_NE(r.code, 0) << "the process should have been killed";
    EXPECT_EQ(slurp(db), before) << "a killed verify changed the database file";
    Database d(db);
    const auto rows = d.read_two_view_geometries();
    EXPECT_EQ(rows.size(), colmap_geometries.size());
    for (const auto& [id, g] : colmap_geometries) EXPECT_EQ(rows.at(id).F, g.F) << "row " << id << " changed";
  }

  fs::copy_file(db, dir + "/one_job.db");
  r = run(lmhls_binary() + " colmap verify --database " + db + " --jobs 2 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[15/15]"), std::string::npos) << "progress on stderr: " << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["pairs"], 15);

  // What verify wrote: a row per matched pair; inliers are raw matches that satisfy the written F.
  {
    Database d(db);
    const auto ims = d.read_images();
    const auto pairs = d.read_matches(ims);
    const auto written = d.read_two_view_geometries();
    ASSERT_EQ(pairs.size(), 15u);
    int with_f = 0, differs_from_colmap = 0;
    for (const DbMatches& m : pairs) {
      ASSERT_TRUE(written.count(m.pair_id));
      const TwoViewGeometry& g = written.at(m.pair_id);
      EXPECT_TRUE(g.config == kUncalibrated || g.config == kPlanarOrPanoramic || g.config == kCalibrated)
          << config_name(g.config);
      std::set<std::pair<std::uint32_t, std::uint32_t>> raw;
      for (int i = 0; i < m.size(); ++i) raw.emplace(m.idx[2 * i], m.idx[2 * i + 1]);
      std::vector<Match> inl;
      for (std::size_t i = 0; i < g.inliers.size(); i += 2) {
        EXPECT_TRUE(raw.count({g.inliers[i], g.inliers[i + 1]}));
        const DbImage &a = ims.at(m.image_id1), &b = ims.at(m.image_id2);
        inl.push_back({a.xy[2 * g.inliers[i]], a.xy[2 * g.inliers[i] + 1], b.xy[2 * g.inliers[i + 1]],
                       b.xy[2 * g.inliers[i + 1] + 1]});
      }
      EXPECT_GE(inl.size(), 15u);
      if (g.F.norm() > 0) {
        ++with_f;
        // The inlier rule of verify: symmetric epipolar residual <= 3 px (float32 keypoints: 1e-3 px slack).
        for (double f : fundamental_residuals_px(g.F, inl)) EXPECT_LE(f, 3.0 + 1e-3);
        if ((g.F - colmap_geometries.at(m.pair_id).F).norm() > 1e-6 * g.F.norm()) ++differs_from_colmap;
      }
    }
    EXPECT_EQ(with_f, 15);
    // The same rows with one job: per-pair results do not depend on scheduling.
    r = run(lmhls_binary() + " colmap verify --database " + dir + "/one_job.db --jobs 1 --quiet", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    Database one(dir + "/one_job.db");
    for (const auto& [id, g] : one.read_two_view_geometries()) {
      EXPECT_EQ(g.config, written.at(id).config);
      EXPECT_EQ(g.inliers, written.at(id).inliers);
      EXPECT_EQ(g.F, written.at(id).F);
    }
    EXPECT_EQ(differs_from_colmap, 15) << "every row must be lmhls's, not COLMAP's";
  }

  // The mapper on lmhls's verification registers every image at the true poses.
  const std::string sparse = dir + "/sparse";
  fs::create_directories(sparse);
  r = run(colmap("mapper --database_path " + db + " --image_path " + images + " --output_path " + sparse +
                 " --Mapper.num_threads 2"),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(sparse + "/0/images.bin")) << r.out;
  EXPECT_FALSE(fs::exists(sparse + "/1")) << "one model expected";
  const Model model = read_model(sparse + "/0");
  ASSERT_EQ(model.images.size(), 6u);
  const PoseErrors pose = evaluate_poses(model, read_strecha_cameras(cams, model));
  ASSERT_EQ(pose.with_truth, 6);
  EXPECT_LE(pose.position_max, kPositionTolerance);
  EXPECT_LE(pose.rotation_max_deg, kRotationToleranceDeg);
  std::cerr << "pose errors: " << pose_errors_json(pose).dump() << "\n";

  // Our COLMAP projection reproduces the errors COLMAP stored (the measure used below for both adjusters).
  Model recomputed = model;
  update_point_errors(recomputed);
  EXPECT_NEAR(mean_point_error(recomputed), mean_point_error(model), 1e-9 * mean_point_error(model));

  // Bundle adjustment of the mapper's model and of a perturbed copy: lmhls ba vs colmap bundle_adjuster.
  Model perturbed = model;
  std::mt19937 rng(7);
  auto noise = [&](double s) { return s * (2.0 * std::uniform_real_distribution<double>(0, 1)(rng) - 1.0); };
  for (auto& [id, p] : perturbed.points) p.xyz += Eigen::Vector3d(noise(0.1), noise(0.1), noise(0.1));
  for (auto& [id, c] : perturbed.cameras) c.params[0] *= 1 + noise(0.02);
  for (auto& [id, im] : perturbed.images) im.tvec += Eigen::Vector3d(noise(0.05), noise(0.05), noise(0.05));
  write_model(perturbed, dir + "/perturbed", true);
  update_point_errors(perturbed);
  EXPECT_GT(mean_point_error(perturbed), 10 * mean_point_error(model)) << "the perturbation must matter";
  for (const std::string& input : {sparse + "/0", dir + "/perturbed"}) {
    const std::string before = slurp(input + "/images.bin") + slurp(input + "/points3D.bin") + slurp(input + "/cameras.bin");
    const std::string out_l = input + "_lmhls", out_c = input + "_colmap";
    fs::create_directories(out_c);
    r = run(lmhls_binary() + " ba --colmap-model " + input + " --out " + out_l + " --max-iterations 100 --json --quiet", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(before, slurp(input + "/images.bin") + slurp(input + "/points3D.bin") + slurp(input + "/cameras.bin"))
        << "the input model must not change";
    r = run(colmap("bundle_adjuster --input_path " + input + " --output_path " + out_c), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    Model mine = read_model(out_l), theirs = read_model(out_c);
    const double stored = mean_point_error(mine);
    update_point_errors(mine);  // what lmhls wrote is what the geometry gives
    EXPECT_NEAR(mean_point_error(mine), stored, 1e-12 * stored);
    update_point_errors(theirs);  // colmap bundle_adjuster does not update the stored errors
    std::cerr << input << ": mean reprojection error lmhls " << mean_point_error(mine) << " px, colmap "
              << mean_point_error(theirs) << " px\n";
    EXPECT_LE(mean_point_error(mine), mean_point_error(theirs) * (1 + kReprojectionSlack));
    // The written model is one COLMAP reads.
    r = run(colmap("model_analyzer --path " + out_l), dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE((r.out + r.err).find("Registered images: 6"), std::string::npos) << r.out << r.err;
  }
  // A text model, and a model whose images share one camera: each result keeps its input's cameras (ids,
  // models), and COLMAP reads both.
  fs::create_directories(dir + "/text");
  r = run(colmap("model_converter --input_path " + sparse + "/0 --output_path " + dir + "/text --output_type TXT"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Model shared = one_camera_for_all(model);
  write_model(shared, dir + "/shared", true);
  for (const std::string& input : {dir + "/text", dir + "/shared"}) {
    r = run(lmhls_binary() + " ba --colmap-model " + input + " --out " + input + "_lmhls --quiet", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Model out = read_model(input + "_lmhls");
    const Model in = read_model(input);
    EXPECT_EQ(out.binary, input == dir + "/shared");
    EXPECT_EQ(out.cameras.size(), input == dir + "/shared" ? 1u : 6u);
    ASSERT_EQ(out.cameras.size(), in.cameras.size());
    for (const auto& [id, c] : in.cameras) {
      EXPECT_EQ(out.cameras.at(id).model, c.model) << id;
      EXPECT_EQ(out.cameras.at(id).params.size(), c.params.size()) << id;
    }
    for (const auto& [id, im] : in.images) EXPECT_EQ(out.images.at(id).camera_id, im.camera_id) << id;
    r = run(colmap("model_analyzer --path " + input + "_lmhls"), dir);
    EXPECT_NE((r.out + r.err).find("Registered images: 6"), std::string::npos) << r.out << r.err;
  }
  // Never over an existing model.
  r = run(lmhls_binary() + " ba --colmap-model " + sparse + "/0 --out " + dir + "/perturbed --quiet", dir);
  EXPECT_EQ(r.code, 7) << r.err;
  r = run(lmhls_binary() + " ba --colmap-model " + sparse + "/0 --out " + sparse + "/0 --quiet", dir);
  EXPECT_EQ(r.code, 7) << r.err;
  fs::remove_all(dir);
}

// 1/2 sum |x^ - x|^2 over every track element in COLMAP's projection (the cost both adjusters minimise).
double colmap_cost(const Model& m) {
  double cost = 0;
  for (const auto& [id, p] : m.points)
    for (const auto& [image, idx] : p.track) {
      const ModelImage& im = m.images.at(image);
      Eigen::Vector2d x;
      if (!project(m.cameras.at(im.camera_id), im, p.xyz, x)) return std::numeric_limits<double>::infinity();
      cost += 0.5 * (x - im.xy[idx]).squaredNorm();
    }
  return cost;
}

// COLMAP's OPENCV cameras (fx, fy, cx, cy, k1, k2, p1, p2) on a model COLMAP made: lmhls ba adjusts them in
// COLMAP's own projection (hls/sba/opencv_camera.hpp) and reaches colmap bundle_adjuster's cost within
// 0.01 % (issue 25's measure), with the refine options on both sides equal: COLMAP's defaults (focal and
// distortion, the principal point held) per image and with one camera shared by every image, and the
// shared camera's principal point refined too. Both run to convergence: COLMAP with zero tolerances stops
// when its trust region collapses, lmhls at a relative change of 1e-12, and what is left between them is
// rounding and the stopping points' difference. lmhls must converge within 5000 iterations, COLMAP is held
// at 1000 (each of its iterations costs about 4x one of lmhls's here). Most mapper runs converge in both
// within 100-200 iterations; in some (the mapper's result varies from run to run) the per-image intrinsics
// lie along a flat valley: on one such model both were still moving after 1000 (COLMAP 176.054 in 22 s,
// lmhls 176.236 in 4.8 s) and lmhls converged at 174.336 after 1392 (7 s), so a common limit of 1000
// compared two unconverged points and failed one run in ten. An lmhls that stops in the valley fails its
// convergence check; one that converges above COLMAP's stopping point fails the cost check. Principal
// points refined per image are not compared: six images' eight intrinsics each, with the principal points
// trading against the rotations, leave a valley flat enough that neither adjuster has converged after 1000
// iterations, and the two stopping points differ by 0.04 % from run to run of the mapper.
TEST_F(ColmapPipeline, OpencvCamerasAdjustedAsColmapWould) {
  const std::string dir = temp_dir("opencv");
  const std::string images = dir + "/images", db = dir + "/database.db", sparse = dir + "/sparse";
  fs::create_directories(images);
  fs::create_directories(sparse);
  fs::create_directories(dir + "/cameras");
  const ViewsConfig config;
  write_views(images, dir + "/cameras", config, render_views(config));
  // The rendered views' calibration as every image's starting camera, as a user of a calibrated camera
  // gives it. COLMAP's own start without one is 1.2 x the image size (768 px), and from there the mapper
  // left, in one run of four, an image with a focal length hundreds of times 560 px; from the known start,
  // 8 runs of 8 calibrated every image and compared all three cases. The mapper still refines each image's
  // camera. The principal point is the renderer's (w - 1) / 2 in COLMAP's convention, where pixel centres
  // sit at +0.5: w / 2.
  const std::string known_calibration = std::to_string(config.focal_px) + "," + std::to_string(config.focal_px) + "," +
                                        std::to_string(config.width / 2.0) + "," + std::to_string(config.height / 2.0) +
                                        ",0,0,0,0";
  // One thread for each of COLMAP's steps: its random seed is fixed (0), but with threads the order of its
  // work, and with it the model it makes, follows the machine's load (under ctest -j2 the start cost moved
  // between 1e3 and 1e7 from run to run, and some runs gave cameras too far apart to share).
  CmdResult r = run(colmap("feature_extractor --database_path " + db + " --image_path " + images +
                           " --ImageReader.camera_model OPENCV --ImageReader.camera_params " + known_calibration +
                           " --SiftExtraction.use_gpu 0"
                           " --SiftExtraction.num_threads 1 --SiftExtraction.max_num_features 2000"),
                    dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(colmap("exhaustive_matcher --database_path " + db + " --SiftMatching.use_gpu 0 --SiftMatching.num_threads 1"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(colmap("mapper --database_path " + db + " --image_path " + images + " --output_path " + sparse +
                 " --Mapper.num_threads 1"),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(sparse + "/0/cameras.bin")) << r.out;
  Model model = read_model(sparse + "/0");
  for (const auto& [id, c] : model.cameras) ASSERT_EQ(c.model, 4) << "OPENCV expected, got " << camera_model_name(c.model);
  // COLMAP's own projection of the model it wrote: every point's stored error is what colmap::project
  // gives (to rounding of the stored doubles), and the kernels' OPENCV camera has the same cost. The two
  // evaluate the projection in different orders (COLMAP through its 3x4 projection matrix), so they agree
  // to the rounding of the image coordinates times the camera's conditioning: about 1e-13 px on most
  // mapper runs, up to 1.5e-10 px on one of nine whose calibrations disagreed (the mapper's result varies
  // from run to run). The tolerance, 1e-9 px, is six times that; a wrong distortion term moves a point by
  // far more (a k2 of 1e-3 left out moves one at radius 0.5 by k2 r^5 f = 0.017 px at these views' 560 px).
  {
    Model recomputed = model;
    update_point_errors(recomputed);
    for (const auto& [id, p] : model.points) EXPECT_NEAR(recomputed.points.at(id).error, p.error, 1e-9 * p.error + 1e-9) << id;
    const BalMapping map = model_to_bal(model, "mapper");
    ASSERT_EQ(map.problem.camera_model, ba::CameraModel::kOpencv);
    EXPECT_NEAR(ba::bal_cost(map.problem), colmap_cost(model), 1e-9 * colmap_cost(model));
  }
  // Moved off the mapper's optimum (which its own global BA already reached), so both have work to do: the
  // points by 0.2 % of the scene's size (the mapper's scale is arbitrary), f_x by 1 %, k1 by 0.01.
  std::mt19937 rng(11);
  auto noise = [&](double s) { return s * (2.0 * std::uniform_real_distribution<double>(0, 1)(rng) - 1.0); };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& [id, p] : model.points) centre += p.xyz / double(model.points.size());
  double size = 0;
  for (const auto& [id, p] : model.points) size += (p.xyz - centre).norm() / double(model.points.size());
  const double step = 0.002 * size;
  for (auto& [id, p] : model.points) p.xyz += Eigen::Vector3d(noise(step), noise(step), noise(step));
  for (auto& [id, c] : model.cameras) c.params[0] *= 1 + noise(0.01), c.params[4] += noise(0.01);
  write_model(model, dir + "/per_image", true);
  const Model shared = one_camera_for_all(model);
  write_model(shared, dir + "/shared", true);
  // The shared cases assume what a user sharing a camera knows: the images come from one camera. The
  // mapper calibrates each image alone, and in some of its runs (its result varies from run to run even on
  // one thread) the calibrations disagree so much that one camera for all starts ten times or more above
  // the per-image start (1e6 to 1e24 against 1e3): a start from which no adjuster is expected to find the
  // same optimum, so those runs compare the per-image case only, and say so.
  // The per-image case assumes the mapper calibrated every image: in some of its runs one or two images get
  // a focal length hundreds of times the rendered 560 px with a k2 of -1e9 that undoes it (a narrow field of
  // view the images cannot support). From there the cost falls without end along f -> inf, k2 -> -inf: on one
  // such model both adjusters were still moving after 1000 (COLMAP) and 2673 (lmhls) iterations, 1 % apart,
  // so the two stopping points say nothing about either adjuster. A focal length over ten times the
  // rendered one marks such a calibration (that run's other four images: 1.45 to 1.52 times); those runs
  // compare the shared cases only, and say so, and a run where neither kind can be compared is skipped.
  std::vector<std::uint32_t> uncalibrated;
  for (const auto& [id, c] : model.cameras)
    if (!(c.params[0] < 10 * config.focal_px && c.params[1] < 10 * config.focal_px)) uncalibrated.push_back(id);
  const bool per_image_calibrated = uncalibrated.empty();
  if (!per_image_calibrated)
    std::cerr << "the mapper left " << uncalibrated.size() << " image(s) uncalibrated (focal length over 10 x "
              << config.focal_px << " px, camera " << uncalibrated.front() << "): the per-image case is not run\n";
  const double per_image_start = colmap_cost(model), shared_start = colmap_cost(shared);
  const bool one_camera_fits = shared_start <= 10 * per_image_start;
  if (!one_camera_fits)
    std::cerr << "the mapper's per-image cameras disagree (one camera for all starts at " << shared_start
              << ", per image at " << per_image_start << "): the shared cases are not run\n";
  struct Run {
    std::string input, lmhls_options, colmap_options;
  };
  const Run runs[] = {{dir + "/per_image", "", ""},
                      {dir + "/shared", "", ""},
                      {dir + "/shared", " --refine-principal-point 1", " --BundleAdjustment.refine_principal_point 1"}};
  if (!per_image_calibrated && !one_camera_fits) GTEST_SKIP() << "the mapper's cameras admit no comparison in this run";
  int k = 0;
  for (const Run& run_case : runs) {
    if (run_case.input == dir + "/shared" && !one_camera_fits) continue;
    if (run_case.input == dir + "/per_image" && !per_image_calibrated) continue;
    SCOPED_TRACE(run_case.input + run_case.lmhls_options);
    const std::string out_l = dir + "/lmhls_" + std::to_string(k), out_c = dir + "/colmap_" + std::to_string(k);
    ++k;
    fs::create_directories(out_c);
    r = run(lmhls_binary() + " ba --colmap-model " + run_case.input + " --out " + out_l +
                " --max-iterations 5000 --json --quiet" + run_case.lmhls_options,
            dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(r.out);
    EXPECT_EQ(report["refined"]["kernel_camera_model"], "OPENCV");
    std::cerr << "lmhls: " << report["iterations"] << " iterations, " << report["status"] << "\n";
    EXPECT_EQ(report["status"].get<std::string>().rfind("converged", 0), 0u) << report["status"];
    r = run(colmap("bundle_adjuster --input_path " + run_case.input + " --output_path " + out_c +
                   " --BundleAdjustment.max_num_iterations 1000" + run_case.colmap_options),
            dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Model in = read_model(run_case.input), mine = read_model(out_l), theirs = read_model(out_c);
    const double c_in = colmap_cost(in), c_mine = colmap_cost(mine), c_theirs = colmap_cost(theirs);
    std::cerr << run_case.input << run_case.lmhls_options << ": cost " << c_in << " -> lmhls " << c_mine << ", colmap "
              << c_theirs << "\n";
    EXPECT_LT(c_theirs, 0.5 * c_in) << "the perturbation must matter";
    EXPECT_LE(c_mine, c_theirs * (1 + 1e-4));
    ASSERT_EQ(mine.cameras.size(), in.cameras.size());
    for (const auto& [id, c] : in.cameras) {
      EXPECT_EQ(mine.cameras.at(id).model, c.model) << id;
      const bool pp = !run_case.lmhls_options.empty();
      for (int q : {2, 3}) {
        if (pp)
          EXPECT_NE(mine.cameras.at(id).params[q], c.params[q]) << id << " principal point refined";
        else
          EXPECT_EQ(mine.cameras.at(id).params[q], c.params[q]) << id << " principal point held";
      }
    }
  }
  // A failing run keeps its models (the mapper's result varies from run to run, so the failing input
  // cannot be made again) for the adjusters to be rerun on them.
  if (HasFailure())
    std::cerr << "the models are kept in " << dir << "\n";
  else
    fs::remove_all(dir);
}

// --- databases verify must refuse, unchanged -------------------------------------------------------------

std::string empty_colmap_database(const std::string& dir) {
  const std::string db = dir + "/empty.db";
  const CmdResult r = run(colmap("database_creator --database_path " + db), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return db;
}

void sql(const std::string& db, const std::string& statements) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(h, statements.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(h);
}

// verify on `db` must fail with `code`, a one-line message naming the file, and the file unchanged.
void expect_refused(const std::string& db, int code, const std::string& dir, const std::string& why) {
  const std::string before = slurp(db);
  const CmdResult r = run(lmhls_binary() + " colmap verify --database " + db, dir);
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_NE(r.err.find(db), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(slurp(db), before) << "the database changed";
  EXPECT_FALSE(fs::exists(db + "-journal"));
}

TEST(ColmapDatabase, ForeignDatabaseRefused) {
  const std::string dir = temp_dir("foreign");
  const std::string db = dir + "/foreign.db";
  sql(db, "CREATE TABLE matches(id INTEGER PRIMARY KEY, name TEXT); INSERT INTO matches VALUES(1, 'x');");
  expect_refused(db, 4, dir, "not a COLMAP database");
  fs::remove_all(dir);
}

TEST(ColmapDatabase, CorruptDatabaseRefused) {
  const std::string dir = temp_dir("corrupt");
  const std::string db = empty_colmap_database(dir);
  sql(db, "PRAGMA journal_mode=DELETE;");  // no WAL left beside it
  std::string bytes = slurp(db);
  ASSERT_GE(bytes.size(), 3 * 4096u);
  // Overwrite the third page (a table's b-tree page) with garbage; the header stays valid.
  const std::size_t page = static_cast<unsigned char>(bytes[16]) * 256 + static_cast<unsigned char>(bytes[17]);
  for (std::size_t k = 2 * page; k < 3 * page; ++k) bytes[k] = static_cast<char>(0xA5 ^ (k * 131));
  { std::ofstream(db, std::ios::binary) << bytes; }
  expect_refused(db, 4, dir, db + ":");
  // Not an SQLite file at all.
  const std::string text = dir + "/text.db";
  { std::ofstream(text) << "this is not a database\n"; }
  expect_refused(text, 4, dir, text + ":");
  fs::remove_all(dir);
}

TEST(ColmapDatabase, MatchesNamingMissingKeypointsRefused) {
  const std::string dir = temp_dir("lying");
  const std::string db = empty_colmap_database(dir);
  // Two images with 2 keypoints each, and a match blob that names keypoint 7.
  sql(db,
      "PRAGMA journal_mode=DELETE;"
      "INSERT INTO cameras VALUES(1, 0, 100, 100, x'000000000000594000000000000049400000000000004940', 0);");
  sql(db,
      "INSERT INTO images(image_id, name, camera_id) VALUES(1, 'a.png', 1), (2, 'b.png', 1);"
      "INSERT INTO keypoints VALUES(1, 2, 2, x'0000803f0000803f0000004000000040'),"
      "                            (2, 2, 2, x'0000803f0000803f0000004000000040');"
      "INSERT INTO matches VALUES(2147483649, 1, 2, x'0000000007000000');");
  expect_refused(db, 4, dir, "names a keypoint that does not exist");
  fs::remove_all(dir);
}

TEST(ColmapDatabase, MissingDatabaseIsNotCreated) {
  const std::string dir = temp_dir("missing");
  const std::string db = dir + "/none.db";
  const CmdResult r = run(lmhls_binary() + " colmap verify --database " + db, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find(db), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lmhls::colmap
