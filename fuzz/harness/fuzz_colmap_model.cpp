// COLMAP sparse models (`lmhls ba --colmap-model DIR`, `lmhls colmap evaluate --model DIR`): read_model on a
// folder holding the three files of one model, then what run_colmap_ba does with it before the adjustment
// (mean_point_error, model_to_bal, update_point_errors).
//
// Input layout: byte 0 = flags (bit 0: binary form, .bin files, else .txt; bits 1, 2, 3: leave cameras,
// images, points3D out), the rest = cameras, images and points3D contents separated by kSep (a part past
// the second separator belongs to points3D). The files are written into one of two folders (txt/, bin/) of a
// per-process temporary folder, overwritten per input, so a model never mixes forms or inputs.
//
// Properties:
//  - a refusal is a UserError naming the folder, one printable line; class 3 (missing) exactly when a file
//    was left out, class 4 (malformed) otherwise;
//  - an accepted model is consistent, as read_model's header promises: every camera has its model's
//    parameter count and a size in [1, 2^20], every image names an existing camera and has a unit
//    quaternion (to 1e-3) and a non-empty name, every point has a non-empty track whose elements name an
//    existing image and 2D point that names the point back (and so no point has the id kNoPoint), every
//    value finite, map keys equal to the ids;
//  - write_model then read_model gives back the same model, exactly: always in the form it was read from
//    (what `lmhls ba --out` writes), and in the other form when the model is representable there (text
//    cannot hold names with a line break or leading or trailing white space, nor 2D point ids beyond
//    2^63 - 1; binary cannot hold names with a NUL byte);
//  - model_to_bal either refuses (class 4 or 5, naming the folder) or gives a consistent BAL problem of at
//    least two cameras with one observation per track element.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/colmap/colmap_ba.hpp"
#include "host/colmap/colmap_model.hpp"

using namespace lmhls;
using namespace lmhls::colmap;

namespace {
namespace fs = std::filesystem;

const std::string kSep = "\n--\n";

bool finite(const Eigen::MatrixXd& v) { return v.allFinite(); }

void check_consistent(const Model& m) {
  for (const auto& [id, c] : m.cameras) {
    FUZZ_CHECK(c.id == id, "camera key %u holds camera %u", id, c.id);
    FUZZ_CHECK(camera_params_count(c.model) >= 0 && c.params.size() == std::size_t(camera_params_count(c.model)),
               "camera %u: model %d with %zu parameters accepted", id, c.model, c.params.size());
    FUZZ_CHECK(c.width >= 1 && c.height >= 1 && c.width <= (1u << 20) && c.height <= (1u << 20),
               "camera %u: size %llux%llu accepted", id, (unsigned long long)c.width, (unsigned long long)c.height);
    for (double v : c.params) FUZZ_CHECK(std::isfinite(v), "camera %u: non-finite parameter accepted", id);
  }
  for (const auto& [id, im] : m.images) {
    FUZZ_CHECK(im.id == id, "image key %u holds image %u", id, im.id);
    FUZZ_CHECK(m.cameras.count(im.camera_id), "image %u names missing camera %u", id, im.camera_id);
    FUZZ_CHECK(finite(im.qvec) && finite(im.tvec), "image %u: non-finite pose accepted", id);
    FUZZ_CHECK(std::abs(im.qvec.norm() - 1) <= 1e-3, "image %u: quaternion of norm %g accepted", id, im.qvec.norm());
    FUZZ_CHECK(!im.name.empty(), "image %u without a name accepted", id);
    FUZZ_CHECK(im.xy.size() == im.point3D_id.size(), "image %u: 2D points and their ids disagree", id);
    for (const Eigen::Vector2d& x : im.xy) FUZZ_CHECK(finite(x), "image %u: non-finite 2D point accepted", id);
  }
  for (const auto& [id, p] : m.points) {
    FUZZ_CHECK(p.id == id, "point key %llu holds point %llu", (unsigned long long)id, (unsigned long long)p.id);
    FUZZ_CHECK(id != kNoPoint, "a point with the id kNoPoint (the 'no 3D point' marker) accepted");
    FUZZ_CHECK(finite(p.xyz) && std::isfinite(p.error), "point %llu: non-finite value accepted", (unsigned long long)id);
    FUZZ_CHECK(!p.track.empty(), "point %llu: empty track accepted", (unsigned long long)id);
    for (const auto& [image, idx] : p.track) {
      const auto it = m.images.find(image);
      FUZZ_CHECK(it != m.images.end() && idx < it->second.xy.size() && it->second.point3D_id[idx] == id,
                 "point %llu: track element (%u, %u) does not refer back", (unsigned long long)id, image, idx);
    }
  }
}

bool same(const Model& a, const Model& b) {
  if (a.cameras.size() != b.cameras.size() || a.images.size() != b.images.size() || a.points.size() != b.points.size())
    return false;
  for (const auto& [id, c] : a.cameras) {
    const auto it = b.cameras.find(id);
    if (it == b.cameras.end()) return false;
    const ModelCamera& d = it->second;
    if (d.id != c.id || d.model != c.model || d.width != c.width || d.height != c.height || d.params != c.params) return false;
  }
  for (const auto& [id, im] : a.images) {
    const auto it = b.images.find(id);
    if (it == b.images.end()) return false;
    const ModelImage& jm = it->second;
    if (jm.id != im.id || jm.camera_id != im.camera_id || jm.qvec != im.qvec || jm.tvec != im.tvec ||
        jm.name != im.name || jm.xy != im.xy || jm.point3D_id != im.point3D_id)
      return false;
  }
  for (const auto& [id, p] : a.points) {
    const auto it = b.points.find(id);
    if (it == b.points.end()) return false;
    const ModelPoint& q = it->second;
    if (q.id != p.id || q.xyz != p.xyz || q.rgb != p.rgb || q.error != p.error || q.track != p.track) return false;
  }
  return true;
}

// Whether write_model in this form can hold the model (see the header). The text reader takes an image's
// name as the rest of its pose line, white space trimmed at both ends (so no line break, no white space
// first or last), and reads 2D point ids as signed 64-bit (-1: none).
bool representable(const Model& m, bool binary) {
  for (const auto& [id, im] : m.images) {
    const std::string& s = im.name;
    if (binary) {
      if (s.find('\0') != std::string::npos) return false;
    } else {
      if (s.find('\n') != std::string::npos || std::isspace(static_cast<unsigned char>(s.front())) ||
          std::isspace(static_cast<unsigned char>(s.back())))
        return false;
      for (std::uint64_t p : im.point3D_id)
        if (p != kNoPoint && p > std::uint64_t(std::numeric_limits<long long>::max())) return false;
    }
  }
  return true;
}

void check_bal(const Model& m, const BalMapping& b) {
  const ba::BalProblem& p = b.problem;
  std::size_t elements = 0;
  for (const auto& [id, pt] : m.points) elements += pt.track.size();
  FUZZ_CHECK(p.num_cameras >= 2 && p.num_observations > 0, "BAL problem of %d cameras, %d observations",
             p.num_cameras, p.num_observations);
  FUZZ_CHECK(std::size_t(p.num_observations) == elements && std::size_t(p.num_points) == m.points.size() &&
                 b.image_of_camera.size() == std::size_t(p.num_cameras) &&
                 b.point_of_index.size() == std::size_t(p.num_points),
             "BAL counts disagree with the model");
  FUZZ_CHECK(p.obs_camera.size() == elements && p.obs_point.size() == elements &&
                 p.observations.size() == 2 * elements && p.cameras.size() == std::size_t(ba::camera_params(p.camera_model)) * std::size_t(p.num_cameras) &&
                 p.points.size() == 3 * std::size_t(p.num_points),
             "BAL array sizes disagree with the counts");
  for (std::size_t o = 0; o < elements; ++o)
    FUZZ_CHECK(p.obs_camera[o] >= 0 && p.obs_camera[o] < p.num_cameras && p.obs_point[o] >= 0 &&
                   p.obs_point[o] < p.num_points,
               "BAL index out of range");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::TempFolder folder("lmhls_fuzz_colmap_model");
  static const std::string txt = folder.path + "/txt", bin = folder.path + "/bin", out = folder.path + "/out";
  static const bool made = fs::create_directory(txt) && fs::create_directory(bin);
  if (!made) std::abort();
  if (size == 0) return 0;

  const std::uint8_t flags = data[0];
  const bool binary = flags & 1;
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string part[3];
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? body.find(kSep, at) : std::string::npos;
    part[k] = body.substr(std::min(at, body.size()), end == std::string::npos ? std::string::npos : end - at);
    at = end == std::string::npos ? body.size() : end + kSep.size();
  }
  const std::string& dir = binary ? bin : txt;
  const char* names[3] = {"cameras", "images", "points3D"};
  bool omitted = false;
  for (int k = 0; k < 3; ++k) {
    const std::string path = dir + "/" + names[k] + (binary ? ".bin" : ".txt");
    if (flags & (2 << k)) {
      ::unlink(path.c_str());
      omitted = true;
    } else {
      fuzz::write_file(path, part[k].data(), part[k].size());
    }
  }

  Model m;
  try {
    m = read_model(dir);
  } catch (const UserError& e) {
    fuzz::check_message(e, dir, {omitted ? ExitCode::kInputMissing : ExitCode::kInputMalformed});
    return 0;
  }
  FUZZ_CHECK(!omitted, "a model with a file left out accepted");
  FUZZ_CHECK(m.binary == binary, "read as the other form");
  check_consistent(m);

  // Round trips: the form read first (as `lmhls ba --out` writes), then the other one if it can hold the model.
  for (const bool form : {binary, !binary}) {
    if (form != binary && !representable(m, form)) continue;
    std::error_code ec;
    fs::remove_all(out, ec);
    write_model(m, out, form);
    const Model r = read_model(out);
    FUZZ_CHECK(r.binary == form && same(m, r), "write_model (%s) does not read back identical", form ? "binary" : "text");
  }

  // The rest of run_colmap_ba before the adjustment.
  (void)mean_point_error(m);
  try {
    const BalMapping b = model_to_bal(m, dir);
    check_bal(m, b);
    Model initial = m;
    (void)update_point_errors(initial);
  } catch (const UserError& e) {
    fuzz::check_message(e, dir, {ExitCode::kInputMalformed, ExitCode::kTooFewData});
  }
  return 0;
}
