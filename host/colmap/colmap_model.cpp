#include "host/colmap/colmap_model.hpp"

#include <unistd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"

namespace lmhls::colmap {
namespace fs = std::filesystem;
namespace {

struct ModelInfo {
  int id;
  const char* name;
  int params;
};
// COLMAP 3.8 src/base/camera_models.h.
const ModelInfo kModels[] = {{0, "SIMPLE_PINHOLE", 3}, {1, "PINHOLE", 4},         {2, "SIMPLE_RADIAL", 4},
                             {3, "RADIAL", 5},         {4, "OPENCV", 8},          {5, "OPENCV_FISHEYE", 8},
                             {6, "FULL_OPENCV", 12},   {7, "FOV", 5},             {8, "SIMPLE_RADIAL_FISHEYE", 4},
                             {9, "RADIAL_FISHEYE", 5}, {10, "THIN_PRISM_FISHEYE", 12}};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ExitCode::kInputMissing, printable(path, 400) + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Little-endian reader over a file's bytes; every read checks the remaining size.
class Bytes {
 public:
  Bytes(std::string data, std::string path) : data_(std::move(data)), path_(std::move(path)) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double real() {
    const double v = get<double>();
    if (!std::isfinite(v)) fail(ExitCode::kInputMalformed, path_ + ": non-finite value at byte " + std::to_string(pos_ - 8));
    return v;
  }
  std::string cstring() {
    const std::size_t end = data_.find('\0', pos_);
    if (end == std::string::npos) fail(ExitCode::kInputMalformed, path_ + ": truncated (unterminated name)");
    std::string s = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  // A count of items of at least `min_bytes` each: checked against what is left before anything is allocated.
  std::uint64_t count(std::size_t min_bytes, const char* what) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > (data_.size() - pos_) / min_bytes)
      fail(ExitCode::kInputMalformed, path_ + ": " + std::to_string(n) + " " + what + " cannot fit in the " +
                                          std::to_string(data_.size() - pos_) + " bytes left");
    return n;
  }
  void expect_end() {
    if (pos_ != data_.size())
      fail(ExitCode::kInputMalformed, path_ + ": " + std::to_string(data_.size() - pos_) + " bytes after the last record");
  }
  const std::string& path() const { return path_; }

 private:
  void need(std::size_t n) {
    if (data_.size() - pos_ < n) fail(ExitCode::kInputMalformed, path_ + ": truncated at byte " + std::to_string(pos_));
  }
  std::string data_, path_;
  std::size_t pos_ = 0;
};

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void cstring(const std::string& s) { out_.append(s).push_back('\0'); }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Text lines without comments and blank lines, each with its 1-based line number.
std::vector<std::pair<int, std::string>> text_lines(const std::string& path, bool keep_blank) {
  std::istringstream in(slurp(path));
  std::vector<std::pair<int, std::string>> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == '#') continue;
    if (line.find_first_not_of(" \t") == std::string::npos && !keep_blank) continue;
    out.emplace_back(n, line);
  }
  return out;
}

template <class T>
T field(std::istringstream& in, const std::string& where) {
  T v;
  if (!(in >> v)) fail(ExitCode::kInputMalformed, where + ": missing or malformed field");
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(v)) fail(ExitCode::kInputMalformed, where + ": non-finite value");
  return v;
}

void check_camera(const ModelCamera& c, const std::string& where) {
  const int n = camera_params_count(c.model);
  if (n < 0) fail(ExitCode::kInputMalformed, where + ": unknown camera model " + std::to_string(c.model));
  if (static_cast<int>(c.params.size()) != n)
    fail(ExitCode::kInputMalformed, where + ": " + camera_model_name(c.model) + " takes " + std::to_string(n) +
                                        " parameters, found " + std::to_string(c.params.size()));
  if (c.width == 0 || c.height == 0 || c.width > (1u << 20) || c.height > (1u << 20))
    fail(ExitCode::kInputMalformed, where + ": image size " + std::to_string(c.width) + "x" + std::to_string(c.height));
}

void read_cameras_bin(Model& m, const std::string& path) {
  const std::string shown = printable(path, 400);
  Bytes b(slurp(path), path);
  const std::uint64_t n = b.count(24, "cameras");
  for (std::uint64_t i = 0; i < n; ++i) {
    ModelCamera c;
    c.id = b.get<std::uint32_t>();
    c.model = b.get<std::int32_t>();
    c.width = b.get<std::uint64_t>();
    c.height = b.get<std::uint64_t>();
    const int np = camera_params_count(c.model);
    if (np < 0) fail(ExitCode::kInputMalformed, shown + ": camera " + std::to_string(c.id) + ": unknown model id " + std::to_string(c.model));
    for (int k = 0; k < np; ++k) c.params.push_back(b.real());
    check_camera(c, shown + ": camera " + std::to_string(c.id));
    if (!m.cameras.emplace(c.id, c).second) fail(ExitCode::kInputMalformed, shown + ": camera " + std::to_string(c.id) + " listed twice");
  }
  b.expect_end();
}

void read_images_bin(Model& m, const std::string& path) {
  const std::string shown = printable(path, 400);
  Bytes b(slurp(path), path);
  const std::uint64_t n = b.count(72, "images");
  for (std::uint64_t i = 0; i < n; ++i) {
    ModelImage im;
    im.id = b.get<std::uint32_t>();
    for (int k = 0; k < 4; ++k) im.qvec[k] = b.real();
    for (int k = 0; k < 3; ++k) im.tvec[k] = b.real();
    im.camera_id = b.get<std::uint32_t>();
    im.name = b.cstring();
    if (im.name.empty()) fail(ExitCode::kInputMalformed, shown + ": image " + std::to_string(im.id) + " without a name");
    const std::uint64_t n2 = b.count(24, "2D points");
    im.xy.resize(n2);
    im.point3D_id.resize(n2);
    for (std::uint64_t k = 0; k < n2; ++k) {
      im.xy[k].x() = b.real();
      im.xy[k].y() = b.real();
      im.point3D_id[k] = b.get<std::uint64_t>();
    }
    if (!m.images.emplace(im.id, std::move(im)).second) fail(ExitCode::kInputMalformed, shown + ": an image id is listed twice");
  }
  b.expect_end();
}

void read_points_bin(Model& m, const std::string& path) {
  const std::string shown = printable(path, 400);
  Bytes b(slurp(path), path);
  const std::uint64_t n = b.count(43, "points");
  for (std::uint64_t i = 0; i < n; ++i) {
    ModelPoint p;
    p.id = b.get<std::uint64_t>();
    for (int k = 0; k < 3; ++k) p.xyz[k] = b.real();
    for (int k = 0; k < 3; ++k) p.rgb[k] = b.get<std::uint8_t>();
    p.error = b.real();  // finite, as the text reader requires
    const std::uint64_t n3 = b.count(8, "track elements");
    for (std::uint64_t k = 0; k < n3; ++k) {
      const std::uint32_t image = b.get<std::uint32_t>();
      p.track.emplace_back(image, b.get<std::uint32_t>());
    }
    if (!m.points.emplace(p.id, std::move(p)).second) fail(ExitCode::kInputMalformed, shown + ": a point id is listed twice");
  }
  b.expect_end();
}

void read_cameras_txt(Model& m, const std::string& path) {
  const std::string shown = printable(path, 400);
  for (const auto& [n, line] : text_lines(path, false)) {
    const std::string where = shown + ":" + std::to_string(n);
    std::istringstream in(line);
    ModelCamera c;
    c.id = field<std::uint32_t>(in, where);
    const std::string name = field<std::string>(in, where);
    c.model = camera_model_id(name);
    if (c.model < 0) fail(ExitCode::kInputMalformed, where + ": unknown camera model '" + printable(name) + "'");
    c.width = field<std::uint64_t>(in, where);
    c.height = field<std::uint64_t>(in, where);
    for (double v; in >> v;) {
      if (!std::isfinite(v)) fail(ExitCode::kInputMalformed, where + ": non-finite parameter");
      c.params.push_back(v);
    }
    if (!in.eof()) fail(ExitCode::kInputMalformed, where + ": malformed parameter");
    check_camera(c, where);
    if (!m.cameras.emplace(c.id, c).second) fail(ExitCode::kInputMalformed, where + ": camera listed twice");
  }
}

void read_images_txt(Model& m, const std::string& path) {
  const std::string shown = printable(path, 400);
  const auto lines = text_lines(path, true);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].second.find_first_not_of(" \t") == std::string::npos) continue;  // blank between images
    const std::string where = shown + ":" + std::to_string(lines[i].first);
    std::istringstream in(lines[i].second);
    ModelImage im;
    im.id = field<std::uint32_t>(in, where);
    for (int k = 0; k < 4; ++k) im.qvec[k] = field<double>(in, where);
    for (int k = 0; k < 3; ++k) im.tvec[k] = field<double>(in, where);
    im.camera_id = field<std::uint32_t>(in, where);
    in >> std::ws;
    std::getline(in, im.name);
    // Trailing white space is not part of the name (COLMAP trims every line): text_lines strips only one CR
    // of a CRLF end, and a name kept ending in CR or blanks would not survive write_model (its line gets
    // one "\n", so a second read loses the CR).
    im.name.erase(im.name.find_last_not_of(" \t\r\v\f") + 1);
    if (im.name.empty()) fail(ExitCode::kInputMalformed, where + ": image without a name");
    if (i + 1 >= lines.size()) fail(ExitCode::kInputMalformed, where + ": the 2D-point line of the image is missing");
    const std::string where2 = shown + ":" + std::to_string(lines[i + 1].first);
    std::istringstream pts(lines[++i].second);
    for (double x; pts >> x;) {
      const double y = field<double>(pts, where2);
      const long long id = field<long long>(pts, where2);
      if (!std::isfinite(x)) fail(ExitCode::kInputMalformed, where2 + ": non-finite value");
      if (id < -1) fail(ExitCode::kInputMalformed, where2 + ": point id " + std::to_string(id));
      im.xy.emplace_back(x, y);
      im.point3D_id.push_back(id < 0 ? kNoPoint : static_cast<std::uint64_t>(id));
    }
    if (!pts.eof()) fail(ExitCode::kInputMalformed, where2 + ": malformed 2D point");
    if (!m.images.emplace(im.id, std::move(im)).second) fail(ExitCode::kInputMalformed, where + ": image listed twice");
  }
}

void read_points_txt(Model& m, const std::string& path) {
  const std::string shown = printable(path, 400);
  for (const auto& [n, line] : text_lines(path, false)) {
    const std::string where = shown + ":" + std::to_string(n);
    std::istringstream in(line);
    ModelPoint p;
    p.id = field<std::uint64_t>(in, where);
    for (int k = 0; k < 3; ++k) p.xyz[k] = field<double>(in, where);
    for (int k = 0; k < 3; ++k) {
      const int c = field<int>(in, where);
      if (c < 0 || c > 255) fail(ExitCode::kInputMalformed, where + ": colour " + std::to_string(c));
      p.rgb[k] = static_cast<std::uint8_t>(c);
    }
    p.error = field<double>(in, where);
    for (std::uint32_t image; in >> image;) p.track.emplace_back(image, field<std::uint32_t>(in, where));
    if (!in.eof()) fail(ExitCode::kInputMalformed, where + ": malformed track");
    if (!m.points.emplace(p.id, std::move(p)).second) fail(ExitCode::kInputMalformed, where + ": point listed twice");
  }
}

// Cross-references: every image's camera exists, every track element names an existing image and 2D point
// that names the point back, no track lists an element twice, and every 2D point that names a 3D point is
// in its track.
void check_references(const Model& m, const std::string& dir) {
  const std::string shown = printable(dir, 400);
  for (const auto& [id, im] : m.images) {
    if (!m.cameras.count(im.camera_id))
      fail(ExitCode::kInputMalformed, shown + ": image " + std::to_string(id) + " names camera " +
                                          std::to_string(im.camera_id) + ", which is not in the model");
    const Eigen::Vector4d& q = im.qvec;
    if (std::abs(q.norm() - 1) > 1e-3)
      fail(ExitCode::kInputMalformed, shown + ": image " + std::to_string(id) + ": quaternion is not of unit norm");
  }
  std::size_t track_elements = 0;
  for (const auto& [id, p] : m.points) {
    // kNoPoint marks a 2D point without a 3D point; a point with that id would "refer back" to such 2D points.
    if (id == kNoPoint)
      fail(ExitCode::kInputMalformed, shown + ": point id " + std::to_string(id) + " is the 'no 3D point' marker");
    if (p.track.empty()) fail(ExitCode::kInputMalformed, shown + ": point " + std::to_string(id) + " has an empty track");
    for (const auto& [image, idx] : p.track) {
      const auto it = m.images.find(image);
      if (it == m.images.end() || idx >= it->second.xy.size() || it->second.point3D_id[idx] != id)
        fail(ExitCode::kInputMalformed, shown + ": point " + std::to_string(id) + ": track element (image " +
                                            std::to_string(image) + ", 2D point " + std::to_string(idx) +
                                            ") does not refer back to it");
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> sorted = p.track;
    std::sort(sorted.begin(), sorted.end());
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice != sorted.end())
      fail(ExitCode::kInputMalformed, shown + ": point " + std::to_string(id) + ": track element (image " +
                                          std::to_string(twice->first) + ", 2D point " + std::to_string(twice->second) +
                                          ") is listed twice");
    track_elements += p.track.size();
  }
  // The other direction: every 2D point that names a 3D point is in that point's track. The tracks hold
  // distinct elements that each name their own point back, so they are exactly the 2D points with a point
  // id when the counts agree; only when they do not is the culprit looked for.
  std::size_t with_point = 0;
  for (const auto& [id, im] : m.images)
    for (const std::uint64_t pid : im.point3D_id) with_point += pid != kNoPoint;
  if (with_point == track_elements) return;
  for (const auto& [id, im] : m.images)
    for (std::size_t idx = 0; idx < im.point3D_id.size(); ++idx) {
      const std::uint64_t pid = im.point3D_id[idx];
      if (pid == kNoPoint) continue;
      const auto it = m.points.find(pid);
      const std::pair<std::uint32_t, std::uint32_t> element(id, static_cast<std::uint32_t>(idx));
      if (it == m.points.end() ||
          std::find(it->second.track.begin(), it->second.track.end(), element) == it->second.track.end())
        fail(ExitCode::kInputMalformed, shown + ": image " + std::to_string(id) + ": 2D point " + std::to_string(idx) +
                                            " names point " + std::to_string(pid) +
                                            (it == m.points.end() ? ", which is not in the model" : ", whose track does not list it"));
    }
}

std::string text_cameras(const Model& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "# Camera list with one line of data per camera:\n"
    << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n# Number of cameras: " << m.cameras.size() << "\n";
  for (const auto& [id, c] : m.cameras) {
    o << id << " " << camera_model_name(c.model) << " " << c.width << " " << c.height;
    for (double v : c.params) o << " " << v;
    o << "\n";
  }
  return o.str();
}

std::string text_images(const Model& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "# Image list with two lines of data per image:\n"
    << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
    << "# Number of images: " << m.images.size() << "\n";
  for (const auto& [id, im] : m.images) {
    o << id;
    for (int k = 0; k < 4; ++k) o << " " << im.qvec[k];
    for (int k = 0; k < 3; ++k) o << " " << im.tvec[k];
    o << " " << im.camera_id << " " << im.name << "\n";
    for (std::size_t k = 0; k < im.xy.size(); ++k) {
      o << (k ? " " : "") << im.xy[k].x() << " " << im.xy[k].y() << " ";
      if (im.point3D_id[k] == kNoPoint)
        o << -1;
      else
        o << im.point3D_id[k];
    }
    o << "\n";
  }
  return o.str();
}

std::string text_points(const Model& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "# 3D point list with one line of data per point:\n"
    << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
    << "# Number of points: " << m.points.size() << "\n";
  for (const auto& [id, p] : m.points) {
    o << id << " " << p.xyz.x() << " " << p.xyz.y() << " " << p.xyz.z() << " " << int(p.rgb[0]) << " "
      << int(p.rgb[1]) << " " << int(p.rgb[2]) << " " << p.error;
    for (const auto& [image, idx] : p.track) o << " " << image << " " << idx;
    o << "\n";
  }
  return o.str();
}

std::string bin_cameras(const Model& m) {
  Writer w;
  w.put<std::uint64_t>(m.cameras.size());
  for (const auto& [id, c] : m.cameras) {
    w.put<std::uint32_t>(id);
    w.put<std::int32_t>(c.model);
    w.put<std::uint64_t>(c.width);
    w.put<std::uint64_t>(c.height);
    for (double v : c.params) w.put(v);
  }
  return std::move(w.str());
}

std::string bin_images(const Model& m) {
  Writer w;
  w.put<std::uint64_t>(m.images.size());
  for (const auto& [id, im] : m.images) {
    w.put<std::uint32_t>(id);
    for (int k = 0; k < 4; ++k) w.put<double>(im.qvec[k]);
    for (int k = 0; k < 3; ++k) w.put<double>(im.tvec[k]);
    w.put<std::uint32_t>(im.camera_id);
    w.cstring(im.name);
    w.put<std::uint64_t>(im.xy.size());
    for (std::size_t k = 0; k < im.xy.size(); ++k) {
      w.put<double>(im.xy[k].x());
      w.put<double>(im.xy[k].y());
      w.put<std::uint64_t>(im.point3D_id[k]);
    }
  }
  return std::move(w.str());
}

std::string bin_points(const Model& m) {
  Writer w;
  w.put<std::uint64_t>(m.points.size());
  for (const auto& [id, p] : m.points) {
    w.put<std::uint64_t>(id);
    for (int k = 0; k < 3; ++k) w.put<double>(p.xyz[k]);
    for (int k = 0; k < 3; ++k) w.put<std::uint8_t>(p.rgb[k]);
    w.put<double>(p.error);
    w.put<std::uint64_t>(p.track.size());
    for (const auto& [image, idx] : p.track) {
      w.put<std::uint32_t>(image);
      w.put<std::uint32_t>(idx);
    }
  }
  return std::move(w.str());
}

}  // namespace

int camera_model_id(const std::string& name) {
  for (const ModelInfo& m : kModels)
    if (name == m.name) return m.id;
  return -1;
}
std::string camera_model_name(int model) {
  for (const ModelInfo& m : kModels)
    if (model == m.id) return m.name;
  return "UNKNOWN(" + std::to_string(model) + ")";
}
int camera_params_count(int model) {
  for (const ModelInfo& m : kModels)
    if (model == m.id) return m.params;
  return -1;
}

Eigen::Matrix3d quaternion_to_matrix(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}
Eigen::Vector4d matrix_to_quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}
Eigen::Matrix3d ModelImage::R() const { return quaternion_to_matrix(qvec); }

Model read_model(const std::string& dir) {
  const std::string shown = printable(dir, 400);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(ExitCode::kInputMissing, shown + ": not a folder (expected a COLMAP model folder)");
  Model m;
  const fs::path d(dir);
  const bool bin = fs::exists(d / "cameras.bin", ec) && fs::exists(d / "images.bin", ec) && fs::exists(d / "points3D.bin", ec);
  const bool txt = fs::exists(d / "cameras.txt", ec) && fs::exists(d / "images.txt", ec) && fs::exists(d / "points3D.txt", ec);
  if (!bin && !txt)
    fail(ExitCode::kInputMissing, shown + ": no COLMAP model (cameras, images, points3D as .bin or .txt)");
  m.binary = bin;
  if (bin) {
    read_cameras_bin(m, (d / "cameras.bin").string());
    read_images_bin(m, (d / "images.bin").string());
    read_points_bin(m, (d / "points3D.bin").string());
  } else {
    read_cameras_txt(m, (d / "cameras.txt").string());
    read_images_txt(m, (d / "images.txt").string());
    read_points_txt(m, (d / "points3D.txt").string());
  }
  check_references(m, dir);
  return m;
}

void write_model(const Model& m, const std::string& dir, bool binary) {
  const std::string shown = printable(dir, 400);
  std::error_code ec;
  const fs::path target = fs::path(dir).lexically_normal();
  if (fs::exists(target, ec) && !(fs::is_directory(target, ec) && fs::is_empty(target, ec)))
    fail(ExitCode::kOutputUnwritable, shown + ": exists and is not an empty folder (a model is never overwritten)");
  fs::path parent = target.parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec)) fail(ExitCode::kOutputUnwritable, shown + ": folder " + printable(parent.string(), 400) + " does not exist");
  const fs::path temp = parent / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
  fs::remove_all(temp, ec);
  if (!fs::create_directory(temp, ec)) fail(ExitCode::kOutputUnwritable, shown + ": cannot create " + printable(temp.string(), 400));
  try {
    const std::pair<const char*, std::string> files[3] = {
        {binary ? "cameras.bin" : "cameras.txt", binary ? bin_cameras(m) : text_cameras(m)},
        {binary ? "images.bin" : "images.txt", binary ? bin_images(m) : text_images(m)},
        {binary ? "points3D.bin" : "points3D.txt", binary ? bin_points(m) : text_points(m)}};
    for (const auto& [name, bytes] : files) {
      std::ofstream out(temp / name, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.flush();
      if (!out) fail(ExitCode::kOutputUnwritable, shown + ": writing " + name + " failed");
    }
    if (fs::exists(target, ec)) fs::remove(target, ec);  // an empty folder only (checked above)
    fs::rename(temp, target, ec);
    if (ec) fail(ExitCode::kOutputUnwritable, shown + ": " + ec.message());
  } catch (...) {
    fs::remove_all(temp, ec);
    throw;
  }
}

bool project(const ModelCamera& c, const ModelImage& im, const Eigen::Vector3d& X, Eigen::Vector2d& xy) {
  const Eigen::Vector3d P = im.R() * X + im.tvec;
  if (!(P.z() > 1e-12)) return false;
  const double u = P.x() / P.z(), v = P.y() / P.z();
  const std::vector<double>& p = c.params;
  double fx, fy, cx, cy, du = 0, dv = 0;
  const double r2 = u * u + v * v;
  switch (c.model) {
    case 0: fx = fy = p[0], cx = p[1], cy = p[2]; break;
    case 1: fx = p[0], fy = p[1], cx = p[2], cy = p[3]; break;
    case 2: fx = fy = p[0], cx = p[1], cy = p[2], du = u * p[3] * r2, dv = v * p[3] * r2; break;
    case 3: {
      fx = fy = p[0], cx = p[1], cy = p[2];
      const double radial = p[3] * r2 + p[4] * r2 * r2;
      du = u * radial, dv = v * radial;
      break;
    }
    case 4: {
      fx = p[0], fy = p[1], cx = p[2], cy = p[3];
      const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7];
      const double radial = k1 * r2 + k2 * r2 * r2;
      du = u * radial + 2 * p1 * u * v + p2 * (r2 + 2 * u * u);
      dv = v * radial + 2 * p2 * u * v + p1 * (r2 + 2 * v * v);
      break;
    }
    case 5: {
      // OPENCV_FISHEYE: equidistant, theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8) with theta = atan(r);
      // on the axis (r below the double epsilon, as COLMAP) no distortion.
      fx = p[0], fy = p[1], cx = p[2], cy = p[3];
      const double r = std::sqrt(r2);
      if (r > std::numeric_limits<double>::epsilon()) {
        const double th = std::atan(r), t2 = th * th;
        const double thd = th * (1 + t2 * (p[4] + t2 * (p[5] + t2 * (p[6] + t2 * p[7]))));
        du = u * thd / r - u, dv = v * thd / r - v;
      }
      break;
    }
    default: return false;
  }
  xy = Eigen::Vector2d(fx * (u + du) + cx, fy * (v + dv) + cy);
  return true;
}

// An observation behind its camera has no reprojection; COLMAP counts it as the largest squared error
// (CalculateSquaredReprojectionError returns the largest double, src/base/projection.cc of COLMAP 3.8),
// so its error is that one's root: finite, so a model with such a point is still one both read.
const double kBehindCameraError = std::sqrt(std::numeric_limits<double>::max());

double update_point_errors(Model& m) {
  double sum = 0;
  long n = 0;
  for (auto& [id, p] : m.points) {
    double s = 0;
    for (const auto& [image, idx] : p.track) {
      const ModelImage& im = m.images.at(image);
      Eigen::Vector2d x;
      const double e = project(m.cameras.at(im.camera_id), im, p.xyz, x) ? (x - im.xy[idx]).norm() : kBehindCameraError;
      s += e;
    }
    p.error = s / p.track.size();
    sum += s;
    n += static_cast<long>(p.track.size());
  }
  return n ? sum / n : 0.0;
}

double mean_point_error(const Model& m) {
  double s = 0;
  long n = 0;
  for (const auto& [id, p] : m.points)
    if (p.error != -1) s += p.error, ++n;
  return n ? s / n : 0.0;
}

}  // namespace lmhls::colmap
