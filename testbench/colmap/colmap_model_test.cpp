// COLMAP models without COLMAP: text and binary round trips, malformed files, and the mapping of COLMAP's
// camera models onto the kernels' BAL camera (host/colmap/colmap_ba.hpp) checked against COLMAP's projection.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <random>

#include "host/ba/bal_problem.hpp"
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
Model synthetic_model(double noise_px) {
  Model m;
  m.cameras[1] = {1, 3, 640, 480, {520, 320, 240, -0.05, 0.01}};
  m.cameras[2] = {2, 1, 640, 480, {500, 530, 318, 243}};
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
  EXPECT_EQ(field(robust.out, "solver"), "\"pcg\"");
  // Cauchy at 0.5 px: rho(s) = a^2 log(1 + s / a^2) < s, so the robust initial cost is the lower one.
  EXPECT_LT(std::stod(field(robust.out, "initial_cost")), std::stod(field(plain.out, "initial_cost")));
  const CmdResult bad = run(base + " --loss tukey", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "lmhls: --loss: expected none, huber or cauchy, got 'tukey'\n");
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

// The BAL problem of a model has the same residuals as COLMAP's projection: cost 0 on exact observations,
// and 1/2 sum |COLMAP residual|^2 with noise (every camera here but the PINHOLE one has fx = fy, whose y
// residuals are scaled by fx / fy as documented).
TEST(ColmapModel, BalMappingMatchesColmapProjection) {
  const Model exact = synthetic_model(0);
  const BalMapping map = model_to_bal(exact, "exact");
  EXPECT_EQ(map.problem.num_cameras, 5);
  EXPECT_EQ(map.problem.num_points, 60);
  EXPECT_EQ(map.problem.num_observations, 300);
  EXPECT_LT(ba::bal_cost(map.problem), 1e-16);

  const Model noisy = synthetic_model(0.5);
  const BalMapping nm = model_to_bal(noisy, "noisy");
  double expected = 0;
  for (const auto& [id, p] : noisy.points)
    for (const auto& [image, idx] : p.track) {
      const ModelImage& im = noisy.images.at(image);
      const ModelCamera& c = noisy.cameras.at(im.camera_id);
      Eigen::Vector2d x;
      ASSERT_TRUE(project(c, im, p.xyz, x));
      Eigen::Vector2d r = x - im.xy[idx];
      if (c.model == 1) r.y() *= c.params[0] / c.params[1];
      expected += 0.5 * r.squaredNorm();
    }
  EXPECT_NEAR(ba::bal_cost(nm.problem), expected, 1e-9 * expected);

  // Back to COLMAP unchanged: same poses, cameras promoted to the models that hold f, k1, k2, the shared
  // camera split, the same reprojection errors.
  const Model back = bal_to_model(noisy, nm, nm.problem);
  for (const auto& [id, im] : noisy.images) {
    EXPECT_LT((back.images.at(id).R() - im.R()).norm(), 1e-12);
    EXPECT_LT((back.images.at(id).tvec - im.tvec).norm(), 1e-12);
  }
  EXPECT_EQ(back.cameras.at(1).model, 3);  // RADIAL stays RADIAL
  EXPECT_EQ(back.cameras.at(2).model, 4);  // PINHOLE -> OPENCV
  EXPECT_NEAR(back.cameras.at(2).params[1], 530, 1e-9);
  EXPECT_EQ(back.cameras.at(3).model, 3);  // SIMPLE_RADIAL -> RADIAL, k2 = 0
  EXPECT_EQ(back.cameras.at(3).params[4], 0);
  EXPECT_EQ(back.cameras.at(4).model, 3);  // SIMPLE_PINHOLE -> RADIAL
  EXPECT_EQ(back.images.at(1).camera_id, 1u);
  EXPECT_EQ(back.images.at(2).camera_id, 5u);  // split off the shared camera 1
  EXPECT_EQ(back.cameras.size(), 5u);
  for (const auto& [id, p] : noisy.points) EXPECT_NEAR(back.points.at(id).error, p.error, 1e-9);
}

TEST(ColmapModel, UnsupportedCameraModelNamed) {
  Model m = synthetic_model(0);
  m.cameras[3].model = 5;  // OPENCV_FISHEYE
  m.cameras[3].params.resize(8, 0.0);
  try {
    model_to_bal(m, "fisheye-model");
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("fisheye-model: camera 3 is OPENCV_FISHEYE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmhls::colmap
