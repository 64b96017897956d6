#include "host/ba/synthetic.hpp"

#include <Eigen/Geometry>

#include <cmath>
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
    const Eigen::Vector3d z = C.normalized();  // camera z axis points away from the scene (BAL: P_z < 0)
    const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R.row(0) = x;
    R.row(1) = y;
    R.row(2) = z;
    const Eigen::AngleAxisd aa(R);
    const Eigen::Vector3d w = aa.angle() * aa.axis();
    const Eigen::Vector3d tr = -R * C;
    double* c = &t.cameras[9 * j];
    for (int k = 0; k < 3; ++k) c[k] = w[k], c[3 + k] = tr[k];
    c[6] = 500 * (1 + 0.1 * rng());
    c[7] = 0.01 * rng();
    c[8] = 0.001 * rng();
  }
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d X;
    do {
      X = Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform()) * 4.0 - Eigen::Vector3d::Constant(2.0);
    } while (X.norm() > 2.0);
    for (int k = 0; k < 3; ++k) t.points[3 * i + k] = X[k];
    const int home = i < m ? i : static_cast<int>(rng.raw() % m);
    int views = o.min_views + static_cast<int>(rng.raw() % (o.max_views - o.min_views + 1));
    if (views > m) views = m;
    for (int v = 0; v < views; ++v) {
      const int j = (home + v) % m;
      double x[2];
      sba::project_point(&t.cameras[9 * j], &t.points[3 * i], x);
      t.obs_camera.push_back(j);
      t.obs_point.push_back(i);
      t.observations.push_back(x[0] + o.noise_px * rng());
      t.observations.push_back(x[1] + o.noise_px * rng());
    }
  }
  t.num_observations = static_cast<int>(t.obs_camera.size());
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
