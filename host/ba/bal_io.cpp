#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "hls/sba/jacobian.hpp"
#include "hls/sba/opencv_camera.hpp"
#include "hls/sba/robust_loss.hpp"
#include "host/ba/bal_problem.hpp"
#include "host/common/atomic_file.hpp"
#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"

namespace lmhls::ba {
namespace {

// Observation blocks are indexed with int (27 words per W/Y block), so 2^26 observations is the ceiling.
constexpr long long kMaxObservations = 1LL << 26;

// Token cursor over the whole text, tracking the line for messages.
class Cursor {
 public:
  Cursor(const std::string& text, const std::string& name) : s_(text), name_(printable(name, 400)) {}

  [[noreturn]] void error(const std::string& what) const {
    fail(ExitCode::kInputMalformed, name_ + ": line " + std::to_string(line_) + ": " + what);
  }

  // Next whitespace-separated token; false at end of text.
  bool next(const char*& begin, const char*& end) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= s_.size()) return false;
    begin = s_.data() + pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    end = s_.data() + pos_;
    return true;
  }

  long long integer(const char* what) {
    const char *b, *e;
    if (!next(b, e)) error(std::string("truncated file: expected ") + what + ", found end of file");
    std::string tok(b, e);
    char* stop = nullptr;
    errno = 0;
    const long long v = std::strtoll(tok.c_str(), &stop, 10);
    if (stop != tok.c_str() + tok.size() || tok.empty())
      error(std::string("expected an integer ") + what + ", found '" + printable(tok) + "'");
    if (errno == ERANGE) error(std::string(what) + " '" + printable(tok) + "' is out of range");
    return v;
  }

  double real(const char* what) {
    const char *b, *e;
    if (!next(b, e)) error(std::string("truncated file: expected ") + what + ", found end of file");
    std::string tok(b, e);
    char* stop = nullptr;
    const double v = std::strtod(tok.c_str(), &stop);
    if (stop != tok.c_str() + tok.size() || tok.empty())
      error(std::string("expected a number for ") + what + ", found '" + printable(tok) + "'");
    if (!std::isfinite(v)) error(std::string("non-finite value '") + printable(tok) + "' for " + what);
    return v;
  }

  bool at_end() {
    const char *b, *e;
    return !next(b, e);
  }

 private:
  const std::string& s_;
  const std::string name_;
  std::size_t pos_ = 0;
  long long line_ = 1;
};

}  // namespace

std::string bal_counts_violation(long long m, long long n, long long k) {
  if (m > 0 && n > 0 && k > 0) return "";
  return "counts must be positive (cameras " + std::to_string(m) + ", points " + std::to_string(n) +
         ", observations " + std::to_string(k) + ")";
}

std::string bal_index_violation(const char* kind, long long index, long long count) {
  if (index >= 0 && index < count) return "";
  return std::string(kind) + " index " + std::to_string(index) + " out of range [0, " + std::to_string(count) + ")";
}

std::string bal_coverage_violation(const BalProblem& p) {
  std::vector<char> cam_seen(p.num_cameras, 0), point_seen(p.num_points, 0);
  for (int o = 0; o < p.num_observations; ++o) {
    cam_seen[p.obs_camera[o]] = 1;
    point_seen[p.obs_point[o]] = 1;
  }
  for (int j = 0; j < p.num_cameras; ++j)
    if (!cam_seen[j]) return "camera " + std::to_string(j) + " has no observation";
  for (int i = 0; i < p.num_points; ++i)
    if (!point_seen[i]) return "point " + std::to_string(i) + " has no observation";
  return "";
}

BalProblem parse_bal(const std::string& text, const std::string& name) {
  Cursor in(text, name);
  const long long m = in.integer("camera count");
  const long long n = in.integer("point count");
  const long long k = in.integer("observation count");
  const auto malformed = [&](const std::string& what) {
    fail(ExitCode::kInputMalformed, printable(name, 400) + ": " + what);
  };
  const std::string counts = bal_counts_violation(m, n, k);
  if (!counts.empty()) malformed("header " + counts);
  // Every camera and point needs an observation, so neither count can exceed the observations.
  if (m > k || n > k)
    malformed("header claims " + std::to_string(m) + " cameras and " + std::to_string(n) + " points but only " +
              std::to_string(k) + " observations (every camera and point needs one)");
  // The smallest text that holds the claimed content: an observation is at least 4 one-character tokens
  // and 4 separators ("0 0 0 0\n", 8 bytes), a parameter at least 2 bytes. Reject before allocating.
  if (k > kMaxObservations)
    malformed("observation count " + std::to_string(k) + " exceeds the supported maximum " +
              std::to_string(kMaxObservations));
  // Only now is 8 k + 2 (9 m + 3 n) <= 14 k free of overflow (m, n <= k <= 2^26; found by fuzz_bal).
  const long long min_bytes = 8 * k + 2 * (9 * m + 3 * n);
  if (min_bytes > static_cast<long long>(text.size()))
    malformed("header claims " + std::to_string(k) + " observations, " + std::to_string(m) + " cameras and " +
              std::to_string(n) + " points, more than the " + std::to_string(text.size()) +
              "-byte file can hold (truncated or corrupt header)");

  BalProblem p;
  p.num_cameras = static_cast<int>(m);
  p.num_points = static_cast<int>(n);
  p.num_observations = static_cast<int>(k);
  p.obs_camera.resize(k);
  p.obs_point.resize(k);
  p.observations.resize(2 * k);
  for (long long o = 0; o < k; ++o) {
    const long long c = in.integer("camera index");
    const long long q = in.integer("point index");
    for (const std::string& bad : {bal_index_violation("camera", c, m), bal_index_violation("point", q, n)})
      if (!bad.empty()) in.error("observation " + std::to_string(o) + ": " + bad);
    p.obs_camera[o] = static_cast<int>(c);
    p.obs_point[o] = static_cast<int>(q);
    p.observations[2 * o] = in.real("observation x");
    p.observations[2 * o + 1] = in.real("observation y");
  }
  p.cameras.resize(9 * m);
  for (auto& v : p.cameras) v = in.real("camera parameter");
  p.points.resize(3 * n);
  for (auto& v : p.points) v = in.real("point coordinate");
  if (!in.at_end()) in.error("unexpected content after the last point coordinate");
  const std::string coverage = bal_coverage_violation(p);
  if (!coverage.empty()) malformed(coverage);
  return p;
}

BalProblem read_bal(const std::string& path) {
  return parse_bal(read_input_file(path, "BAL file"), path);
}

int camera_params(CameraModel model) {
  return model == CameraModel::kBal ? sba::BalCamera::kParams : sba::OpencvCamera::kParams;
}

const char* camera_model_name(CameraModel model) {
  switch (model) {
    case CameraModel::kBal: return "BAL";
    case CameraModel::kOpencv: return "OPENCV";
    case CameraModel::kOpencvFisheye: return "OPENCV_FISHEYE";
  }
  return "unknown";
}

std::string format_bal(const BalProblem& p) {
  if (p.camera_model != CameraModel::kBal)
    throw std::logic_error(std::string("format_bal: ") + camera_model_name(p.camera_model) + " cameras are not BAL's");
  std::ostringstream out;
  out << p.num_cameras << ' ' << p.num_points << ' ' << p.num_observations << '\n';
  out << std::setprecision(17);
  for (int o = 0; o < p.num_observations; ++o)
    out << p.obs_camera[o] << ' ' << p.obs_point[o] << ' ' << p.observations[2 * o] << ' '
        << p.observations[2 * o + 1] << '\n';
  for (double v : p.cameras) out << v << '\n';
  for (double v : p.points) out << v << '\n';
  return out.str();
}

void write_bal(const std::string& path, const BalProblem& problem) {
  const std::string text = format_bal(problem);
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

namespace {

// x^ of observation o in the problem's camera model.
void predict(const BalProblem& p, int o, double x[2]) {
  const std::size_t j = static_cast<std::size_t>(camera_params(p.camera_model)) * p.obs_camera[o];
  const double* X = &p.points[3 * static_cast<std::size_t>(p.obs_point[o])];
  switch (p.camera_model) {
    case CameraModel::kBal: sba::BalCamera::project_point(&p.cameras[j], X, x); return;
    case CameraModel::kOpencv: sba::OpencvCamera::project_point(&p.cameras[j], X, x); return;
    case CameraModel::kOpencvFisheye: sba::OpencvFisheyeCamera::project_point(&p.cameras[j], X, x); return;
  }
}

}  // namespace

double bal_cost(const BalProblem& p) {
  double cost = 0;
  for (int o = 0; o < p.num_observations; ++o) {
    double x[2];
    predict(p, o, x);
    const double ex = x[0] - p.observations[2 * o], ey = x[1] - p.observations[2 * o + 1];
    cost += 0.5 * (ex * ex + ey * ey);
  }
  return cost;
}

double bal_cost(const BalProblem& p, RobustLoss loss, double scale) {
  if (loss == RobustLoss::kNone) return bal_cost(p);
  double sum = 0;
  for (int o = 0; o < p.num_observations; ++o) {
    double x[2];
    predict(p, o, x);
    const double ex = p.observations[2 * o] - x[0], ey = p.observations[2 * o + 1] - x[1];
    sum += robust_rho<sba::kSbaCauchyLog>(loss, ex * ex + ey * ey, scale);
  }
  return 0.5 * sum;
}

}  // namespace lmhls::ba
