#include "host/ba/synthetic.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>
#include <random>
#include <string>

#include "hls/sba/camera_model.hpp"
#include "host/common/errors.hpp"

namespace lmhls::ba {
namespace {

class Normal {
 public:
  explicit Normal(std::uint64_t seed) : gen_(seed) {}
  double uniform() { return (static_cast<double>(gen_() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  double operator()() {  // Box-Muller
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform(), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  std::uint64_t raw() { return gen_(); }

 private:
  std::mt19937_64 gen_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// Rotation (angle-axis) and translation of a camera at C looking at `target`, BAL convention (the camera's
// z axis points away from the scene, P_z < 0 in front).
void look_at(const Eigen::Vector3d& C, const Eigen::Vector3d& target, double* c) {
  const Eigen::Vector3d z = (C - target).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.row(0) = x;
  R.row(1) = y;
  R.row(2) = z;
  const Eigen::AngleAxisd aa(R);
  const Eigen::Vector3d w = aa.angle() * aa.axis();
  const Eigen::Vector3d tr = -R * C;
  for (int k = 0; k < 3; ++k) c[k] = w[k], c[3 + k] = tr[k];
}

// Three uniform draws in a fixed order. Not Vector3d(rng.uniform(), rng.uniform(), rng.uniform()): the
// order in which function arguments are evaluated is unspecified (gcc evaluates these right to left, clang
// left to right), so the same seed gave different problems with the two compilers. The draws go to z, y, x,
// the order gcc used, so the problems of every test and benchmark figure made with gcc stay the same.
Eigen::Vector3d uniform3(Normal& rng) {
  Eigen::Vector3d v;
  v.z() = rng.uniform();
  v.y() = rng.uniform();
  v.x() = rng.uniform();
  return v;
}

void intrinsics(Normal& rng, double* c) {
  c[6] = 500 * (1 + 0.1 * rng());
  c[7] = 0.01 * rng();
  c[8] = 0.001 * rng();
}

void observe(const SyntheticOptions& o, Normal& rng, BalProblem& t, int j, int i) {
  double x[2];
  sba::project_point(&t.cameras[9 * j], &t.points[3 * i], x);
  t.obs_camera.push_back(j);
  t.obs_point.push_back(i);
  t.observations.push_back(x[0] + o.noise_px * rng());
  t.observations.push_back(x[1] + o.noise_px * rng());
}

// Index drawn with probability proportional to the weights whose running sums are `cum` (binary search).
int draw(Normal& rng, const std::vector<double>& cum) {
  const double u = rng.uniform() * cum.back();
  const auto at = std::upper_bound(cum.begin(), cum.end(), u) - cum.begin();
  return static_cast<int>(std::min<long>(at, static_cast<long>(cum.size()) - 1));
}

// The banded (video-sequence) layout described in synthetic.hpp, at the true parameters.
BalProblem banded(const SyntheticOptions& o, Normal& rng) {
  const int m = o.cameras, n = o.points;
  BalProblem t;
  t.num_cameras = m;
  t.num_points = n;
  t.cameras.resize(9 * m);
  t.points.resize(3 * n);
  const bool ring = m >= 26;
  const double span = ring ? 2 * M_PI : 0.25 * m;
  for (int j = 0; j < m; ++j) {
    const double phi = ring ? 2 * M_PI * j / m : -0.5 * span + span * j / (m - 1);
    const Eigen::Vector3d C(10 * std::sin(phi), 0.5 * std::sin(3 * phi), 10 * std::cos(phi));
    look_at(C, Eigen::Vector3d::Zero(), &t.cameras[9 * j]);
    intrinsics(rng, &t.cameras[9 * j]);
  }
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d X;
    do {
      X = uniform3(rng) * 4.0 - Eigen::Vector3d::Constant(2.0);
    } while (X.norm() > 2.0);
    for (int k = 0; k < 3; ++k) t.points[3 * i + k] = X[k];
    const int home = i < m ? i : static_cast<int>(rng.raw() % m);
    int views = o.min_views + static_cast<int>(rng.raw() % (o.max_views - o.min_views + 1));
    if (views > m) views = m;
    for (int v = 0; v < views; ++v) observe(o, rng, t, (home + v) % m, i);
  }
  t.num_observations = static_cast<int>(t.obs_camera.size());
  return t;
}

// The photo-collection layout described in synthetic.hpp, at the true parameters.
BalProblem make_collection(const SyntheticOptions& o, Normal& rng) {
  const int m = o.cameras, n = o.points;
  const int sites = std::max(2, m / 40);
  const int links = std::min(sites - 1, m - 2 * sites);  // linking cameras, one per neighbouring pair
  if (links < 1) fail(ExitCode::kUsage, "synthetic problem: a collection needs at least 5 cameras");
  const int grid = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(sites))));
  std::vector<Eigen::Vector3d> centre(sites);
  for (int k = 0; k < sites; ++k) {  // snake order: consecutive landmarks are grid neighbours
    const int row = k / grid, col = row % 2 == 0 ? k % grid : grid - 1 - k % grid;
    centre[k] = Eigen::Vector3d(30.0 * col, 0.0, 30.0 * row);
  }
  BalProblem t;
  t.num_cameras = m;
  t.num_points = n;
  t.cameras.resize(9 * m);
  t.points.resize(3 * n);
  // Cameras of each landmark: two each first, the rest by Zipf weights 1 / (k + 1); the last `links`
  // cameras link landmark k and k + 1.
  std::vector<std::vector<int>> members(sites);
  std::vector<double> site_cum(sites);
  for (int k = 0; k < sites; ++k) site_cum[k] = (k ? site_cum[k - 1] : 0.0) + 1.0 / (k + 1);
  const int plain = m - links;
  for (int j = 0; j < plain; ++j) {
    const int k = j < 2 * sites ? j / 2 : draw(rng, site_cum);
    members[k].push_back(j);
    const double phi = 2 * M_PI * rng.uniform(), radius = 10 * (1 + 0.2 * rng.uniform());
    const Eigen::Vector3d C = centre[k] + Eigen::Vector3d(radius * std::sin(phi), 1.5 * rng(), radius * std::cos(phi));
    look_at(C, centre[k], &t.cameras[9 * j]);
    intrinsics(rng, &t.cameras[9 * j]);
  }
  for (int l = 0; l < links; ++l) {
    const int j = plain + l;
    const Eigen::Vector3d mid = 0.5 * (centre[l] + centre[l + 1]);
    const Eigen::Vector3d along = (centre[l + 1] - centre[l]).normalized();
    const Eigen::Vector3d side = Eigen::Vector3d::UnitY().cross(along);
    look_at(mid + 40.0 * side + Eigen::Vector3d(0, 1.5 * rng(), 0), mid, &t.cameras[9 * j]);
    intrinsics(rng, &t.cameras[9 * j]);
    members[l].push_back(j);
    members[l + 1].push_back(j);
  }
  // Camera popularity: Pareto(alpha 1.2) weights, running sums per landmark.
  std::vector<double> popularity(m);
  for (double& w : popularity) w = std::pow(rng.uniform(), -1.0 / 1.2);
  std::vector<std::vector<double>> cum(sites);
  std::vector<double> point_cum(sites);
  for (int k = 0; k < sites; ++k) {
    double run = 0;
    for (int j : members[k]) cum[k].push_back(run += popularity[j]);
    point_cum[k] = (k ? point_cum[k - 1] : 0.0) + members[k].size();
  }
  // Home camera of a point: camera i for the first m points (every camera observes something), then a
  // landmark by its camera count and a camera of it by popularity.
  std::vector<int> site_of(m, -1);
  for (int k = 0; k < sites; ++k)
    for (int j : members[k])
      if (site_of[j] < 0) site_of[j] = k;
  std::vector<int> seen;
  std::vector<unsigned char> taken(m, 0);
  for (int i = 0; i < n; ++i) {
    const int k = i < m ? site_of[i] : draw(rng, point_cum);
    const int home = i < m ? i : members[k][draw(rng, cum[k])];
    const Eigen::Vector3d X = centre[k] + [&] {
      Eigen::Vector3d d;
      do d = uniform3(rng) * 4.0 - Eigen::Vector3d::Constant(2.0);
      while (d.norm() > 2.0);
      return d;
    }();
    for (int c = 0; c < 3; ++c) t.points[3 * i + c] = X[c];
    const int size = static_cast<int>(members[k].size());
    const double len = 2.0 / std::pow(rng.uniform(), 1.0 / 1.5);
    const int views = std::min(size, static_cast<int>(std::min(len, 1e6)));
    seen.assign(1, home);
    taken[home] = 1;
    // Rejection sampling by popularity while the track is at most half the landmark; beyond, the
    // remaining cameras in member order (a long track sees most of its landmark anyway).
    for (int tries = 0; static_cast<int>(seen.size()) < views && tries < 8 * views; ++tries) {
      const int j = members[k][draw(rng, cum[k])];
      if (!taken[j] && 2 * views <= size) taken[j] = 1, seen.push_back(j);
      if (2 * views > size) break;
    }
    for (int q = 0; q < size && static_cast<int>(seen.size()) < views; ++q)
      if (!taken[members[k][q]]) taken[members[k][q]] = 1, seen.push_back(members[k][q]);
    for (int j : seen) {
      taken[j] = 0;
      observe(o, rng, t, j, i);
    }
    if (t.obs_camera.size() > (std::size_t{1} << 26))
      fail(ExitCode::kUsage, "synthetic problem: more than 2^26 observations; use fewer points");
  }
  t.num_observations = static_cast<int>(t.obs_camera.size());
  return t;
}

}  // namespace

SyntheticProblem make_synthetic(const SyntheticOptions& o) {
  if (o.cameras < 2 || o.cameras > 100000)
    fail(ExitCode::kUsage, "synthetic problem: cameras must be in 2..100000, got " + std::to_string(o.cameras));
  if (o.points < o.cameras)
    fail(ExitCode::kUsage, "synthetic problem: need at least as many points as cameras (" +
                               std::to_string(o.points) + " < " + std::to_string(o.cameras) + ")");
  if (o.min_views < 2 || o.max_views < o.min_views)
    fail(ExitCode::kUsage, "synthetic problem: views must satisfy 2 <= min_views <= max_views");
  if (!(o.noise_px >= 0)) fail(ExitCode::kUsage, "synthetic problem: noise must be >= 0");
  Normal rng(o.seed);
  const int m = o.cameras;
  BalProblem t = o.visibility == VisibilityKind::kCollection ? make_collection(o, rng) : banded(o, rng);
  SyntheticProblem out;
  out.truth = t;
  out.initial = t;
  for (int j = 0; j < m; ++j) {
    double* c = &out.initial.cameras[9 * j];
    for (int k = 0; k < 3; ++k) c[k] += o.perturb_rotation * rng();
    for (int k = 3; k < 6; ++k) c[k] += o.perturb_translation * rng();
    c[6] *= 1 + o.perturb_focal * rng();
  }
  for (double& v : out.initial.points) v += o.perturb_point * rng();
  return out;
}

}  // namespace lmhls::ba
