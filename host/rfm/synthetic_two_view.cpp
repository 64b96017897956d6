#include "host/rfm/synthetic_two_view.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace lmhls {

std::uint64_t DeterministicRng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double DeterministicRng::uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }

double DeterministicRng::normal() {
  const double u1 = 1.0 - uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

TwoView make_two_view(const TwoViewSpec& spec) {
  DeterministicRng rng(spec.seed);
  Eigen::Matrix3d K;
  K << spec.focal_px, 0, spec.width / 2.0, 0, spec.focal_px, spec.height / 2.0, 0, 0, 1;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(spec.rotation_deg * M_PI / 180.0, axis).toRotationMatrix();
  const Eigen::Vector3d C2(spec.baseline, 0.1 * spec.baseline, 0.05 * spec.baseline);
  const Eigen::Vector3d t = -R * C2;  // camera 2: X2 = R X + t
  Eigen::Matrix3d tx;
  tx << 0, -t(2), t(1), t(2), 0, -t(0), -t(1), t(0), 0;
  const Eigen::Matrix3d F = K.inverse().transpose() * tx * R * K.inverse();

  TwoView out;
  out.F_true = canonical_fundamental(F);
  int guard = 0;
  while (static_cast<int>(out.exact.size()) < spec.matches && guard++ < 1000 * spec.matches) {
    // A point in camera 1's view frustum at depth 4..10 (non-planar by construction).
    const double depth = 4.0 + 6.0 * rng.uniform();
    const double u = spec.width * (0.05 + 0.9 * rng.uniform()), v = spec.height * (0.05 + 0.9 * rng.uniform());
    const Eigen::Vector3d X = depth * (K.inverse() * Eigen::Vector3d(u, v, 1));
    const Eigen::Vector3d X2 = R * X + t;
    if (X2(2) <= 0.5) continue;
    const Eigen::Vector3d p2 = K * X2 / X2(2);
    if (p2(0) < 0 || p2(0) >= spec.width || p2(1) < 0 || p2(1) >= spec.height) continue;
    const Match exact{u, v, p2(0), p2(1)};
    Match noisy{u + spec.noise_px * rng.normal(), v + spec.noise_px * rng.normal(),
                p2(0) + spec.noise_px * rng.normal(), p2(1) + spec.noise_px * rng.normal()};
    if (rng.uniform() < spec.outlier_fraction) {
      noisy.x2 = spec.width * rng.uniform();
      noisy.y2 = spec.height * rng.uniform();
    }
    out.exact.push_back(exact);
    out.noisy.push_back(noisy);
  }
  return out;
}

}  // namespace lmhls
