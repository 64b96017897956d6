// COLMAP models without COLMAP: text and binary round trips, malformed files, and the mapping of COLMAP's
// camera models onto the kernels' BAL camera (host/colmap/colmap_ba.hpp) checked against COLMAP's projection.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <random>

#include "hls/sba/sba_layout.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/colmap/colmap_ba.hpp"
#include "host/colmap/colmap_model.hpp"
#include "host/common/errors.hpp"
#include "testbench/colmap/colmap_test_util.hpp"

namespace lmhls::colmap {
namespace {

namespace fs = std::filesystem;
using testing::slurp;
using testing::temp_dir;
using testing::CmdResult;
using testing::lmhls_binary;
using testing::run;

// Four images looking at a cloud of points 5 m ahead: cameras 1 (RADIAL) shared by images 1 and 2,
// 2 (PINHOLE, fx != fy), 3 (SIMPLE_RADIAL), 4 (SIMPLE_PINHOLE). Observations are the exact projections plus
// `noise_px` (uniform, deterministic).
// Camera 2 is PINHOLE (so the model is adjusted in COLMAP's OPENCV), or SIMPLE_RADIAL (then every camera
// is BAL's).
Model synthetic_model(double noise_px, bool pinhole = true) {
  Model m;
  m.cameras[1] = {1, 3, 640, 480, {520, 320, 240, -0.05, 0.01}};
  m.cameras[2] = pinhole ? ModelCamera{2, 1, 640, 480, {500, 530, 318, 243}}
                         : ModelCamera{2, 2, 640, 480, {505, 318, 243, -0.02}};
  m.cameras[3] = {3, 2, 640, 480, {540, 322, 238, 0.03}};
  m.cameras[4] = {4, 0, 640, 480, {510, 320, 240}};
  const std::uint32_t camera_of[4] = {1, 1, 2, 3};
  std::mt19937 rng(3);
  auto u = [&](double s) { return s * (2.0 * std::uniform_real_distribution<double>(0, 1)(rng) - 1.0); };
  for (std::uint32_t id = 1; id <= 5; ++id) {
    ModelImage im;
    im.id = id;
    im.camera_id = id <= 4 ? camera_of[id - 1] : 4;
    im.name = "img" + std::to_string(id) + ".png";
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.05 * id, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.02 * id, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    im.qvec = matrix_to_quaternion(R);
    im.tvec = Eigen::Vector3d(-0.3 * id, 0.05 * id, 0.1);
    m.images[id] = im;
  }
  for (std::uint64_t pid = 1; pid <= 60; ++pid) {
    ModelPoint p;
    p.id = pid;
    p.xyz = Eigen::Vector3d(u(1.5), u(1.0), 5 + u(1.0));
    p.rgb = {static_cast<std::uint8_t>(pid), 20, 30};
    for (auto& [id, im] : m.images) {
      Eigen::Vector2d x;
      if (!project(m.cameras.at(im.camera_id), im, p.xyz, x)) throw std::logic_error("point behind the camera");
      im.xy.push_back(x + Eigen::Vector2d(u(noise_px), u(noise_px)));
      im.point3D_id.push_back(pid);
      p.track.emplace_back(id, static_cast<std::uint32_t>(im.xy.size() - 1));
    }
    m.points[pid] = p;
  }
  // An image point without a 3D point.
  m.images[1].xy.emplace_back(10.5, 20.25);
  m.images[1].point3D_id.push_back(kNoPoint);
  update_point_errors(m);
  return m;
}

void expect_same(const Model& a, const Model& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (const auto& [id, c] : a.cameras) {
    const ModelCamera& d = b.cameras.at(id);
    EXPECT_EQ(c.model, d.model);
    EXPECT_EQ(c.width, d.width);
    EXPECT_EQ(c.params, d.params);
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (const auto& [id, im] : a.images) {
    const ModelImage& j = b.images.at(id);
    EXPECT_EQ(im.name, j.name);
    EXPECT_EQ(im.camera_id, j.camera_id);
    EXPECT_EQ(im.qvec, j.qvec);
    EXPECT_EQ(im.tvec, j.tvec);
    EXPECT_EQ(im.xy, j.xy);
    EXPECT_EQ(im.point3D_id, j.point3D_id);
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, p] : a.points) {
    EXPECT_EQ(p.xyz, b.points.at(id).xyz);
    EXPECT_EQ(p.rgb, b.points.at(id).rgb);
    EXPECT_EQ(p.error, b.points.at(id).error);
    EXPECT_EQ(p.track, b.points.at(id).track);
  }
}

TEST(ColmapModel, BinaryAndTextRoundTrip) {
  const std::string dir = temp_dir("roundtrip");
  const Model m = synthetic_model(0.3);
  write_model(m, dir + "/bin", true);
  write_model(m, dir + "/txt", false);
  EXPECT_TRUE(fs::exists(dir + "/bin/points3D.bin"));
  EXPECT_TRUE(fs::exists(dir + "/txt/points3D.txt"));
  const Model b = read_model(dir + "/bin"), t = read_model(dir + "/txt");
  EXPECT_TRUE(b.binary);
  EXPECT_FALSE(t.binary);
  expect_same(m, b);
  expect_same(m, t);  // 17 significant digits: doubles read back exactly
  // Never over an existing model; no temporary folder left behind.
  EXPECT_THROW(write_model(m, dir + "/bin", true), UserError);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().rfind(".", 0), std::string::npos);
  fs::remove_all(dir);
}

// `lmhls ba --colmap-model` takes every option of `lmhls ba` (they used to be dropped silently: a COLMAP
// run with --loss cauchy or --pcg-tolerance adjusted with least squares and the defaults) and refuses a
// bad one with the same line.
TEST(ColmapModel, BaOptionsReachTheColmapPath) {
  const std::string dir = temp_dir("options");
  write_model(synthetic_model(0.3), dir + "/m", false);
  const std::string base = lmhls_binary() + " ba --colmap-model " + dir + "/m --json --quiet --max-iterations 3";
  const CmdResult plain = run(base, dir), robust = run(base + " --loss cauchy --loss-scale 0.5 --solver pcg", dir);
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(robust.code, 0) << robust.err;
  const auto field = [](const std::string& json, const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\": ");
    return at == std::string::npos ? std::string() : json.substr(at + key.size() + 4, json.find_first_of(",\n", at) - at - key.size() - 4);
  };
  EXPECT_EQ(field(plain.out, "loss"), "\"none\"");
  EXPECT_EQ(field(robust.out, "loss"), "\"cauchy\"");
  // The model shares a camera and holds the radial terms its models lack: the solve is over the free
  // parameters (CHOLMOD), and the requested pcg is answered with one warning line.
  EXPECT_EQ(field(robust.out, "solver"), "\"sparse\"");
  EXPECT_NE(robust.err.find("warning: --solver pcg does not take shared or held camera parameters"), std::string::npos)
      << robust.err;
  // Cauchy at 0.5 px: rho(s) = a^2 log(1 + s / a^2) < s, so the robust initial cost is the lower one.
  EXPECT_LT(std::stod(field(robust.out, "initial_cost")), std::stod(field(plain.out, "initial_cost")));
  const CmdResult bad = run(base + " --loss tukey", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "lmhls: --loss: expected none, huber or cauchy, got 'tukey'\n");
  // COLMAP's refine options: intrinsics held leave only the 5 poses free; the options mean nothing for a
  // BAL problem. The model has a PINHOLE camera, so it is adjusted in COLMAP's OPENCV model (fx and fy
  // apart): RADIAL f k1 k2, PINHOLE fx fy, SIMPLE_RADIAL f k1, SIMPLE_PINHOLE f.
  const CmdResult held = run(base + " --refine-focal-length 0 --refine-extra-params 0", dir);
  ASSERT_EQ(held.code, 0) << held.err;
  EXPECT_EQ(field(held.out, "free_camera_parameters"), "30");
  EXPECT_EQ(field(held.out, "focal_length"), "false");
  EXPECT_EQ(field(plain.out, "free_camera_parameters"), std::to_string(30 + 3 + 2 + 2 + 1));
  EXPECT_EQ(field(plain.out, "kernel_camera_model"), "\"OPENCV\"");
  // Poses held (COLMAP's refine_extrinsics 0): only the 8 intrinsics are free, and the written poses are
  // the input's (through angle-axis and back: 1e-12).
  const CmdResult fixed = run(base + " --refine-extrinsics 0 --out " + dir + "/posed", dir);
  ASSERT_EQ(fixed.code, 0) << fixed.err;
  EXPECT_EQ(field(fixed.out, "free_camera_parameters"), "8");
  const Model in = read_model(dir + "/m"), posed = read_model(dir + "/posed");
  for (const auto& [id, im] : in.images) {
    EXPECT_LT((posed.images.at(id).R() - im.R()).norm(), 1e-12) << id;
    EXPECT_LT((posed.images.at(id).tvec - im.tvec).norm(), 1e-12) << id;
  }
  // The principal point refined: cx, cy of each of the 4 cameras free besides, and said so; the shipped
  // tops, which take BAL cameras, refuse the model in one line before anything is printed.
  const CmdResult pp = run(base + " --refine-principal-point 1", dir);
  ASSERT_EQ(pp.code, 0) << pp.err;
  EXPECT_EQ(field(pp.out, "principal_point"), "true");
  EXPECT_EQ(field(pp.out, "free_camera_parameters"), std::to_string(30 + 8 + 8));
  const CmdResult on_top = run(base + " --refine-principal-point 1 --backend csim", dir);
  EXPECT_EQ(on_top.code, 2);
  EXPECT_NE(on_top.err.find("the shipped tops take BAL cameras"), std::string::npos) << on_top.err;
  EXPECT_EQ(std::count(on_top.err.begin(), on_top.err.end(), '\n'), 1) << on_top.err;
  EXPECT_EQ(on_top.out, "");
  const CmdResult bal = run(lmhls_binary() + " ba " + dir + "/none.bal --refine-focal-length 0", dir);
  EXPECT_EQ(bal.code, 2);
  EXPECT_EQ(bal.err, "lmhls: ba: --refine-focal-length applies to --colmap-model only\n");
  fs::remove_all(dir);
}

TEST(ColmapModel, MalformedFilesNamed) {
  const std::string dir = temp_dir("malformed");
  write_model(synthetic_model(0), dir + "/m", true);
  const std::string images = dir + "/m/images.bin";
  const std::string good = slurp(images);
  auto expect_error = [&](const std::string& bytes, const std::string& text) {
    { std::ofstream(images, std::ios::binary) << bytes; }
    try {
      read_model(dir + "/m");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const UserError& e) {
      EXPECT_EQ(e.code(), ExitCode::kInputMalformed);
      EXPECT_NE(std::string(e.what()).find(images), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect_error(good.substr(0, good.size() / 2), "images.bin: ");  // "truncated" or "cannot fit"
  expect_error(good.substr(0, 30), "images.bin: ");
  std::string lying = good;
  lying[7] = 0x7f;  // image count ~ 2^62: must be refused before anything is allocated
  expect_error(lying, "cannot fit");
  expect_error(good + "xx", "after the last record");
  { std::ofstream(images, std::ios::binary) << good; }
  std::ofstream(dir + "/m/cameras.bin", std::ios::binary | std::ios::app) << "x";
  EXPECT_THROW(read_model(dir + "/m"), UserError);
  try {
    read_model(dir + "/none");
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInputMissing);
  }
  fs::remove_all(dir);
}

// Tracks and 2D points must agree both ways: a 2D point naming a 3D point whose track leaves it out, one
// naming a point that does not exist, and a track listing an element twice are each refused, naming the
// folder, the image or point and the 2D point.
TEST(ColmapModel, InconsistentTracksRefused) {
  const std::string dir = temp_dir("tracks");
  auto refusal = [&](const Model& m, const std::string& name) {
    write_model(m, dir + "/" + name, false);
    try {
      read_model(dir + "/" + name);
    } catch (const UserError& e) {
      EXPECT_EQ(e.code(), ExitCode::kInputMalformed);
      EXPECT_NE(std::string(e.what()).find(dir + "/" + name + ": "), std::string::npos) << e.what();
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Model m = synthetic_model(0);
  m.images[1].point3D_id.back() = 7;  // the spare 2D point names point 7, whose track does not list it
  EXPECT_NE(refusal(m, "not-in-track").find("image 1: 2D point 60 names point 7, whose track does not list it"),
            std::string::npos);
  m = synthetic_model(0);
  m.images[1].point3D_id.back() = 999;
  EXPECT_NE(refusal(m, "no-such-point").find("names point 999, which is not in the model"), std::string::npos);
  m = synthetic_model(0);
  m.points[5].track.push_back(m.points[5].track.front());
  EXPECT_NE(refusal(m, "twice").find("point 5: track element (image 1, 2D point 4) is listed twice"),
            std::string::npos);
  EXPECT_EQ(refusal(synthetic_model(0), "consistent"), "accepted");
  fs::remove_all(dir);
}

// The problem of a model has COLMAP's residuals: cost 0 on exact observations, and 1/2 sum |COLMAP
// residual|^2 with noise, in BAL's camera model when every camera is one (SIMPLE_PINHOLE, SIMPLE_RADIAL,
// RADIAL, principal point held) and in COLMAP's OPENCV otherwise (here: a PINHOLE camera).
double colmap_cost(const Model& m) {
  double cost = 0;
  for (const auto& [id, p] : m.points)
    for (const auto& [image, idx] : p.track) {
      const ModelImage& im = m.images.at(image);
      Eigen::Vector2d x;
      if (!project(m.cameras.at(im.camera_id), im, p.xyz, x)) throw std::logic_error("behind the camera");
      cost += 0.5 * (x - im.xy[idx]).squaredNorm();
    }
  return cost;
}

TEST(ColmapModel, BalMappingMatchesColmapProjection) {
  for (const bool pinhole : {false, true}) {
    SCOPED_TRACE(pinhole ? "with a PINHOLE camera: OPENCV" : "BAL");
    const Model exact = synthetic_model(0, pinhole);
    const BalMapping map = model_to_bal(exact, "exact");
    EXPECT_EQ(map.problem.camera_model, pinhole ? ba::CameraModel::kOpencv : ba::CameraModel::kBal);
    EXPECT_EQ(map.problem.num_cameras, 5);
    EXPECT_EQ(map.problem.num_points, 60);
    EXPECT_EQ(map.problem.num_observations, 300);
    EXPECT_LT(ba::bal_cost(map.problem), 1e-16);
    const Model noisy = synthetic_model(0.5, pinhole);
    const BalMapping nm = model_to_bal(noisy, "noisy");
    const double expected = colmap_cost(noisy);
    EXPECT_NEAR(ba::bal_cost(nm.problem), expected, 1e-9 * expected);
    EXPECT_EQ(ba::free_parameters_violation(nm.free, 5), "");
    // Back to COLMAP unchanged: same poses, the same cameras with their ids and models, the same
    // reprojection errors.
    const Model back = bal_to_model(noisy, nm, nm.problem);
    for (const auto& [id, im] : noisy.images) {
      EXPECT_LT((back.images.at(id).R() - im.R()).norm(), 1e-12);
      EXPECT_LT((back.images.at(id).tvec - im.tvec).norm(), 1e-12);
      EXPECT_EQ(back.images.at(id).camera_id, im.camera_id);
    }
    ASSERT_EQ(back.cameras.size(), noisy.cameras.size());
    for (const auto& [id, c] : noisy.cameras) {
      EXPECT_EQ(back.cameras.at(id).model, c.model) << id;
      ASSERT_EQ(back.cameras.at(id).params.size(), c.params.size()) << id;
      for (std::size_t k = 0; k < c.params.size(); ++k)
        EXPECT_NEAR(back.cameras.at(id).params[k], c.params[k], 1e-12 * std::abs(c.params[k])) << id << " " << k;
    }
    for (const auto& [id, p] : noisy.points) EXPECT_NEAR(back.points.at(id).error, p.error, 1e-9);
  }
  // The free parameters in OPENCV's 14 (pose, fx fy cx cy, four distortion terms): 6 per image, then each
  // camera's focal lengths and distortion once, in the order the images first use them: camera 1 (RADIAL,
  // images 1 and 2) f at fx and fy, k1 k2; camera 2 (PINHOLE) fx, fy; camera 3 (SIMPLE_RADIAL) f, k1;
  // camera 4 (SIMPLE_PINHOLE) f. Principal points held, as is what a model lacks.
  const BalMapping nm = model_to_bal(synthetic_model(0.5), "noisy");
  const ba::FreeParameters& free = nm.free;
  ASSERT_EQ(free.width, 14);
  EXPECT_EQ(free.count, 5 * 6 + 3 + 2 + 2 + 1);
  const auto at = [&](int image, int p) { return free.index[14 * image + p]; };
  for (int p = 6; p < 14; ++p) EXPECT_EQ(at(0, p), at(1, p)) << p;  // images 1, 2 share camera 1
  for (int image : {0, 2, 3}) {
    EXPECT_EQ(at(image, 8), -1) << image;  // cx, cy held
    EXPECT_EQ(at(image, 9), -1) << image;
  }
  EXPECT_EQ(at(0, 6), at(0, 7));                       // RADIAL: one f at fx and fy
  EXPECT_GE(at(0, 10), 0);                             // k1, k2 free,
  EXPECT_GE(at(0, 11), 0);
  EXPECT_EQ(at(0, 12), -1);                            // p1, p2 held at 0
  EXPECT_NE(at(2, 6), at(2, 7));                       // PINHOLE: fx, fy apart
  for (int p = 10; p < 14; ++p) EXPECT_EQ(at(2, p), -1) << p;
  EXPECT_EQ(at(3, 6), at(3, 7));                       // SIMPLE_RADIAL: f, k1
  EXPECT_GE(at(3, 10), 0);
  EXPECT_EQ(at(3, 11), -1);
  EXPECT_EQ(at(4, 6), at(4, 7));                       // SIMPLE_PINHOLE: f alone
  EXPECT_EQ(at(4, 10), -1);
}

// Adjusted as COLMAP would: the shared camera is one camera, the models keep their parameters, and the
// cost falls. Noise 0.5 px, the start the truth with its poses and focal lengths moved.
TEST(ColmapModel, SharedCameraIsAdjustedAsOneAndModelsKeepTheirParameters) {
  Model noisy = synthetic_model(0.5);
  for (auto& [id, c] : noisy.cameras) c.params[0] *= 1.01;
  for (auto& [id, im] : noisy.images) im.tvec += Eigen::Vector3d(0.01, -0.01, 0.02);
  const BalMapping map = model_to_bal(noisy, "noisy");
  ba::BaOptions o;
  o.free = map.free;
  o.max_iterations = 100;
  const ba::BaResult r = ba::bundle_adjust(map.problem, o);
  ASSERT_NE(r.status, ba::BaStatus::kNonFinite);
  EXPECT_LT(r.final_cost, 0.5 * r.initial_cost);
  // The costs are COLMAP's: the adjuster's final cost is that of the written model.
  const Model back = bal_to_model(noisy, map, r.refined);
  EXPECT_NEAR(colmap_cost(back), r.final_cost, 1e-9 * r.final_cost);
  ASSERT_EQ(back.cameras.size(), noisy.cameras.size());
  for (const auto& [id, c] : noisy.cameras) {
    EXPECT_EQ(back.cameras.at(id).model, c.model);
    EXPECT_EQ(back.cameras.at(id).params.size(), c.params.size());
  }
  // Images 1 and 2 (camera 1) carry one copy of its intrinsics, to the bit, and its one focal length
  // stays one (fx = fy).
  for (int p = 6; p < 14; ++p) EXPECT_EQ(r.refined.cameras[p], r.refined.cameras[14 + p]) << p;
  EXPECT_EQ(r.refined.cameras[6], r.refined.cameras[7]);
  // The principal points are held (COLMAP's default); the PINHOLE camera's fx and fy both move.
  for (const auto& [id, c] : noisy.cameras) {
    const std::vector<double>& q = back.cameras.at(id).params;
    const int cx = c.model == 1 ? 2 : 1;
    EXPECT_EQ(q[cx], c.params[cx]) << id;
    EXPECT_EQ(q[cx + 1], c.params[cx + 1]) << id;
  }
  EXPECT_NE(back.cameras.at(2).params[0], noisy.cameras.at(2).params[0]);
  EXPECT_NE(back.cameras.at(2).params[1], noisy.cameras.at(2).params[1]);
}

// Two cameras of one COLMAP model (camera 1 for images 1-3, camera 2 for images 4-5), 80 points seen by
// every image, observations from colmap::project (written from COLMAP's formulas apart from the kernels').
Model two_camera_model(int model, const std::vector<double>& c1, const std::vector<double>& c2) {
  Model m;
  m.cameras[1] = {1, model, 640, 480, c1};
  m.cameras[2] = {2, model, 640, 480, c2};
  std::mt19937 rng(7);
  auto u = [&](double s) { return s * (2.0 * std::uniform_real_distribution<double>(0, 1)(rng) - 1.0); };
  for (std::uint32_t id = 1; id <= 5; ++id) {
    ModelImage im;
    im.id = id;
    im.camera_id = id <= 3 ? 1 : 2;
    im.name = "v" + std::to_string(id) + ".png";
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.08 * id - 0.2, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.03 * id, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    im.qvec = matrix_to_quaternion(R);
    im.tvec = Eigen::Vector3d(-0.4 * id + 1.2, 0.05 * id, 0.2);
    m.images[id] = im;
  }
  for (std::uint64_t pid = 1; pid <= 80; ++pid) {
    ModelPoint p;
    p.id = pid;
    p.xyz = Eigen::Vector3d(u(2.5), u(1.8), 5 + u(1.5));
    for (auto& [id, im] : m.images) {
      Eigen::Vector2d x;
      if (!project(m.cameras.at(im.camera_id), im, p.xyz, x)) throw std::logic_error("point behind the camera");
      im.xy.push_back(x);
      im.point3D_id.push_back(pid);
      p.track.emplace_back(id, static_cast<std::uint32_t>(im.xy.size() - 1));
    }
    m.points[pid] = p;
  }
  update_point_errors(m);
  return m;
}

// OPENCV and OPENCV_FISHEYE are adjusted in their own projection: the mapped problem's cost is COLMAP's,
// and from intrinsics and poses moved off exact observations the adjuster returns to a cost of zero (to
// rounding: 1e-16 of the start) and to the intrinsics the observations were made with -- every one of the 8,
// principal point included when refined (the refine option), and the distortion terms to 1e-6 of the
// focal length's pixel scale. The analytic Jacobian and central differences reach the same end.
TEST(ColmapModel, OpencvAndFisheyeCamerasAreAdjustedInTheirOwnProjection) {
  struct Case {
    int model;
    ba::CameraModel kernel;
    std::vector<double> c1, c2;
  };
  const Case cases[] = {
      {4, ba::CameraModel::kOpencv, {510, 505, 321, 242, -0.08, 0.02, 0.001, -0.0015}, {530, 528, 318, 239, 0.05, -0.01, -0.002, 0.001}},
      {5, ba::CameraModel::kOpencvFisheye, {410, 405, 321, 242, 0.04, -0.01, 0.003, -0.001}, {420, 425, 318, 239, -0.02, 0.01, 0, 0}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(camera_model_name(c.model));
    const Model truth = two_camera_model(c.model, c.c1, c.c2);
    Model start = truth;
    for (auto& [id, cam] : start.cameras) {
      cam.params[0] *= 1.01, cam.params[1] *= 0.99, cam.params[2] += 2, cam.params[3] -= 1.5;
      cam.params[4] += 0.01, cam.params[6] += 0.0005;
    }
    for (auto& [id, im] : start.images) im.tvec += Eigen::Vector3d(0.01, -0.01, 0.02);
    ColmapRefine refine;
    refine.principal_point = true;
    const BalMapping map = model_to_bal(start, "start", refine);
    ASSERT_EQ(map.problem.camera_model, c.kernel);
    EXPECT_EQ(map.free.count, 5 * 6 + 2 * 8);
    EXPECT_NEAR(ba::bal_cost(map.problem), colmap_cost(start), 1e-9 * colmap_cost(start));
    EXPECT_LT(ba::bal_cost(model_to_bal(truth, "truth", refine).problem), 1e-16);
    for (const sba::JacobianMode mode : {sba::JacobianMode::kAnalytic, sba::JacobianMode::kCentralDifference}) {
      SCOPED_TRACE(mode == sba::JacobianMode::kAnalytic ? "analytic" : "central differences");
      ba::BaOptions o;
      o.free = map.free;
      o.max_iterations = 200;
      o.function_tolerance = o.parameter_tolerance = 1e-14;
      o.jacobian = mode;
      const ba::BaResult r = ba::bundle_adjust(map.problem, o);
      ASSERT_NE(r.status, ba::BaStatus::kNonFinite);
      EXPECT_LT(r.final_cost, 1e-16 * r.initial_cost) << r.initial_cost;
      const Model back = bal_to_model(start, map, r.refined);
      EXPECT_NEAR(colmap_cost(back), r.final_cost, 1e-12 + 1e-9 * r.final_cost);
      for (const auto& [id, cam] : truth.cameras) {
        const std::vector<double>& q = back.cameras.at(id).params;
        ASSERT_EQ(back.cameras.at(id).model, c.model);
        ASSERT_EQ(q.size(), cam.params.size());
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(q[k], cam.params[k], 1e-6 * cam.params[0]) << id << " " << k;
        for (int k = 4; k < 8; ++k) EXPECT_NEAR(q[k], cam.params[k], 1e-6) << id << " " << k;
      }
    }
  }
}

// Refining the principal point of a model BAL's camera could take (SIMPLE_RADIAL, RADIAL, SIMPLE_PINHOLE)
// adjusts it in OPENCV's projection, the single focal length staying one (fx = fy to the bit), the terms the
// model lacks held at 0, and returns to the principal points the observations were made with.
TEST(ColmapModel, RefiningThePrincipalPointKeepsTheModel) {
  Model truth = synthetic_model(0, false);
  Model start = truth;
  for (auto& [id, cam] : start.cameras) cam.params[1] += 3, cam.params[2] -= 2;
  ColmapRefine refine;
  refine.principal_point = true;
  const BalMapping map = model_to_bal(start, "start", refine);
  ASSERT_EQ(map.problem.camera_model, ba::CameraModel::kOpencv);
  ba::BaOptions o;
  o.free = map.free;
  o.max_iterations = 200;
  o.function_tolerance = o.parameter_tolerance = 1e-14;
  const ba::BaResult r = ba::bundle_adjust(map.problem, o);
  ASSERT_NE(r.status, ba::BaStatus::kNonFinite);
  EXPECT_LT(r.final_cost, 1e-16 * r.initial_cost) << r.initial_cost;
  for (int j = 0; j < r.refined.num_cameras; ++j) {
    const double* cam = &r.refined.cameras[14 * j];
    EXPECT_EQ(cam[6], cam[7]) << j;
    for (int k = 12; k < 14; ++k) EXPECT_EQ(cam[k], 0.0) << j << " " << k;  // p1, p2: no model here has them
  }
  const Model back = bal_to_model(start, map, r.refined);
  for (const auto& [id, cam] : truth.cameras) {
    EXPECT_NEAR(back.cameras.at(id).params[1], cam.params[1], 1e-6) << id;
    EXPECT_NEAR(back.cameras.at(id).params[2], cam.params[2], 1e-6) << id;
  }
}

TEST(ColmapModel, UnsupportedCameraModelNamed) {
  Model m = synthetic_model(0);
  m.cameras[3].model = 7;  // FOV
  m.cameras[3].params.resize(5, 0.0);
  try {
    model_to_bal(m, "fov-model");
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("fov-model: camera 3 is FOV"), std::string::npos) << e.what();
  }
  // A fisheye camera beside others: one camera model per problem.
  m = synthetic_model(0);
  m.cameras[3] = {3, 5, 640, 480, {540, 540, 322, 238, 0.01, 0, 0, 0}};
  try {
    model_to_bal(m, "mixed");
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("mixed: camera 3 is OPENCV_FISHEYE and camera"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmhls::colmap
