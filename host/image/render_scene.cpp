#include "host/image/render_scene.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lmhls::image {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Integer hash (xorshift-multiply finaliser): the only source of randomness, identical on every platform.
std::uint32_t mix(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
std::uint32_t hash4(std::uint32_t a, std::int32_t b, std::int32_t c, std::uint32_t d) {
  return mix(a ^ mix(static_cast<std::uint32_t>(b) ^ mix(static_cast<std::uint32_t>(c) ^ mix(d))));
}
double unit(std::uint32_t h) { return (h >> 8) * (1.0 / 16777216.0); }  // [0, 1)

// A rectangle O + a U + b V, a, b in [0, 1], with U and V orthogonal; its texture coordinates are
// (a |U|, b |V|) in metres.
struct Patch {
  Vector3d O, U, V;
  std::uint32_t texture;
  double shade;  // per-face brightness factor (a fixed Lambertian-like shading)
};

std::vector<Patch> build_scene(const PairConfig& c) {
  const std::uint32_t s = c.texture_seed * 97U;
  std::vector<Patch> p;
  if (c.planar_only) {
    p.push_back({Vector3d(-9, -7, 9), Vector3d(18, 0, 0), Vector3d(0, 14, 0), s + 1, 1.0});
    if (c.planar_with_box) {
      p.push_back({Vector3d(-0.4, -0.4, 5.7), Vector3d(0.8, 0, 0), Vector3d(0, 0.8, 0), s + 3, 1.05});   // front
      p.push_back({Vector3d(-0.4, -0.4, 6.5), Vector3d(0, 0, -0.8), Vector3d(0, 0.8, 0), s + 4, 0.75});  // left
      p.push_back({Vector3d(0.4, -0.4, 5.7), Vector3d(0, 0, 0.8), Vector3d(0, 0.8, 0), s + 5, 0.8});     // right
    }
    return p;
  }
  p.push_back({Vector3d(-6, 1, 1.5), Vector3d(12, 0, 0), Vector3d(0, 0, 11), s + 1, 0.85});   // ground
  p.push_back({Vector3d(-6, -5, 9), Vector3d(12, 0, 0), Vector3d(0, 6, 0), s + 2, 1.0});      // back wall
  p.push_back({Vector3d(-0.4, -0.2, 4.0), Vector3d(1.4, 0, 0), Vector3d(0, 1.2, 0), s + 3, 1.05});   // box front
  p.push_back({Vector3d(-0.4, -0.2, 5.2), Vector3d(0, 0, -1.2), Vector3d(0, 1.2, 0), s + 4, 0.75});  // box left
  p.push_back({Vector3d(1.0, -0.2, 4.0), Vector3d(0, 0, 1.2), Vector3d(0, 1.2, 0), s + 5, 0.8});     // box right
  p.push_back({Vector3d(-0.4, -0.2, 5.2), Vector3d(1.4, 0, 0), Vector3d(0, 0, -1.2), s + 6, 1.1});   // box top
  p.push_back({Vector3d(-2.6, -1.5, 3.0), Vector3d(1.2, 0, 3.5), Vector3d(0, 2.5, 0), s + 7, 0.95}); // panel
  p.push_back({Vector3d(1.8, -1.8, 6.2), Vector3d(0.8, 0, 0), Vector3d(0, 2.8, 0), s + 8, 1.0});     // pillar front
  p.push_back({Vector3d(1.8, -1.8, 7.0), Vector3d(0, 0, -0.8), Vector3d(0, 2.8, 0), s + 9, 0.7});    // pillar left
  return p;
}

// Smooth value noise on a lattice of `cell` metres, in [-1, 1].
double value_noise(std::uint32_t tex, std::uint32_t layer, double s, double t, double cell) {
  const double x = s / cell, y = t / cell;
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
  const double ux = x - fx, uy = y - fy;
  const double sx = ux * ux * (3 - 2 * ux), sy = uy * uy * (3 - 2 * uy);
  auto corner = [&](std::int32_t dx, std::int32_t dy) { return 2 * unit(hash4(tex, ix + dx, iy + dy, layer)) - 1; };
  const double a = corner(0, 0) + sx * (corner(1, 0) - corner(0, 0));
  const double b = corner(0, 1) + sx * (corner(1, 1) - corner(0, 1));
  return a + sy * (b - a);
}

// Random shapes, one per lattice cell and kept inside it so only the cell's own hash matters: discs
// (layer 10) and squares (layer 11). Returns the grey-level offset.
double shapes(std::uint32_t tex, double s, double t, double cell, std::uint32_t layer, bool square) {
  const double fx = std::floor(s / cell), fy = std::floor(t / cell);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
  const std::uint32_t h = hash4(tex, ix, iy, layer);
  if (unit(h) > 0.75) return 0.0;
  const double r = cell * (0.12 + 0.22 * unit(mix(h + 1)));
  const double cx = fx * cell + r + (cell - 2 * r) * unit(mix(h + 2));
  const double cy = fy * cell + r + (cell - 2 * r) * unit(mix(h + 3));
  const double amp = (unit(mix(h + 4)) < 0.5 ? -1 : 1) * (55 + 70 * unit(mix(h + 5)));
  const double dx = s - cx, dy = t - cy;
  const bool inside = square ? (std::abs(dx) < r * 0.8 && std::abs(dy) < r * 0.8) : (dx * dx + dy * dy < r * r);
  return inside ? amp : 0.0;
}

double texture(std::uint32_t tex, double s, double t) {
  double g = 128 + 38 * value_noise(tex, 1, s, t, 0.45) + 18 * value_noise(tex, 2, s, t, 0.11);
  g += shapes(tex, s, t, 0.21, 10, false);
  g += shapes(tex, s + 0.07, t + 0.13, 0.34, 11, true);
  return g;
}

struct Hit {
  double depth = std::numeric_limits<double>::infinity();  // ray parameter (ray direction not normalised)
  int patch = -1;
  double s = 0, t = 0;
};

// The patches as seen from one ray origin: everything of the intersection test that does not depend on the
// ray direction, computed once per origin instead of once per ray (a view casts 9 rays per pixel). Per ray
// the test is then two dot products and a point; written out in scalars, in the order Eigen evaluates
// them for 3-vectors ((x0 y0 + x1 y1) + x2 y2, no contraction on the x86-64 baseline), so the images are
// the same bits as with Eigen's expressions, and an unoptimised (sanitizer) build need not inline them.
struct PatchFromOrigin {
  double n[3];       // U x V
  double n_dot_po;   // n . (O - origin)
  double O[3];
  double U[3], V[3];
  double uu, vv;     // |U|^2, |V|^2
  double ulen, vlen; // |U|, |V|
};

struct SceneFromOrigin {
  std::vector<PatchFromOrigin> patches;
  double o[3];

  SceneFromOrigin(const std::vector<Patch>& scene, const Vector3d& origin) : o{origin.x(), origin.y(), origin.z()} {
    patches.reserve(scene.size());
    for (const Patch& p : scene) {
      const Vector3d n = p.U.cross(p.V), po = p.O - origin;
      patches.push_back({{n.x(), n.y(), n.z()}, n.dot(po), {p.O.x(), p.O.y(), p.O.z()},
                         {p.U.x(), p.U.y(), p.U.z()}, {p.V.x(), p.V.y(), p.V.z()},
                         p.U.squaredNorm(), p.V.squaredNorm(), p.U.norm(), p.V.norm()});
    }
  }

  // The nearest patch the ray origin + lambda dir (lambda > 0) meets.
  Hit cast(const Vector3d& dir) const {
    const double d[3] = {dir.x(), dir.y(), dir.z()};
    Hit best;
    for (int i = 0; i < static_cast<int>(patches.size()); ++i) {
      const PatchFromOrigin& p = patches[i];
      const double denom = p.n[0] * d[0] + p.n[1] * d[1] + p.n[2] * d[2];
      if (std::abs(denom) < 1e-12) continue;
      const double lambda = p.n_dot_po / denom;
      if (lambda <= 1e-9 || lambda >= best.depth) continue;
      const double q[3] = {o[0] + lambda * d[0] - p.O[0], o[1] + lambda * d[1] - p.O[1], o[2] + lambda * d[2] - p.O[2]};
      const double a = (q[0] * p.U[0] + q[1] * p.U[1] + q[2] * p.U[2]) / p.uu;
      const double b = (q[0] * p.V[0] + q[1] * p.V[1] + q[2] * p.V[2]) / p.vv;
      if (a < 0 || a > 1 || b < 0 || b > 1) continue;
      best.depth = lambda;
      best.patch = i;
      best.s = a * p.ulen;
      best.t = b * p.vlen;
    }
    return best;
  }
};

double radians(double deg) { return deg * M_PI / 180.0; }

PinholeCamera make_camera(const PairConfig& c, bool second) {
  PinholeCamera cam;
  cam.K << c.focal_px, 0, (c.width - 1) / 2.0, 0, c.focal_px, (c.height - 1) / 2.0, 0, 0, 1;
  if (!second) return cam;
  // Q rotates camera-2 axes into the world (camera-1) frame; R = Q^T maps world into camera 2.
  const Matrix3d Q = (Eigen::AngleAxisd(radians(c.yaw_deg), Vector3d::UnitY()) *
                      Eigen::AngleAxisd(radians(c.pitch_deg), Vector3d::UnitX()) *
                      Eigen::AngleAxisd(radians(c.roll_deg), Vector3d::UnitZ()))
                         .toRotationMatrix();
  const Vector3d C = c.baseline_m * c.baseline_dir.normalized();
  cam.R = Q.transpose();
  cam.t = -cam.R * C;
  return cam;
}

Vector3d ray_direction(const PinholeCamera& cam, double u, double v) {
  return cam.R.transpose() * (cam.K.inverse() * Vector3d(u, v, 1));
}

cv::Mat render_view(const PairConfig& c, const std::vector<Patch>& scene, const PinholeCamera& cam,
                    std::uint32_t view) {
  cv::Mat img(c.height, c.width, CV_8UC1);
  const SceneFromOrigin from_centre(scene, cam.centre());
  const Matrix3d back = cam.R.transpose() * cam.K.inverse();
  constexpr int kSub = 3;  // 3x3 supersampling against aliasing at disc edges and on the far ground
  for (int y = 0; y < c.height; ++y) {
    auto* row = img.ptr<std::uint8_t>(y);
    for (int x = 0; x < c.width; ++x) {
      double sum = 0;
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i) {
          const double u = x + (i - 1) / 3.0, v = y + (j - 1) / 3.0;
          const Hit h = from_centre.cast(back * Vector3d(u, v, 1));
          const double period = c.texture_period_m;
          const double ts = period > 0 ? std::fmod(h.s, period) : h.s, tt = period > 0 ? std::fmod(h.t, period) : h.t;
          sum += h.patch < 0 ? 128.0 : scene[h.patch].shade * texture(scene[h.patch].texture, ts, tt);
        }
      double g = sum / (kSub * kSub);
      if (c.noise_grey > 0) {  // sum of four uniforms: near-Gaussian, variance 4/12 before scaling
        double n = 0;
        for (std::uint32_t k = 0; k < 4; ++k) n += unit(hash4(view * 7919U + k, x, y, c.texture_seed));
        g += c.noise_grey * (n - 2.0) * std::sqrt(3.0);
      }
      row[x] = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
    }
  }
  return img;
}

}  // namespace

Eigen::Matrix3d fundamental_from_cameras(const PinholeCamera& c1, const PinholeCamera& c2) {
  // Relative pose of camera 2 with respect to camera 1: R = R2 R1^T, t = t2 - R t1.
  const Matrix3d R = c2.R * c1.R.transpose();
  const Vector3d t = c2.t - R * c1.t;
  Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Matrix3d F = c2.K.inverse().transpose() * tx * R * c1.K.inverse();
  // Reported normalisation (as canonical_fundamental of the RFM host): unit Frobenius norm, largest-magnitude
  // entry positive.
  Eigen::Index r = 0, k = 0;
  F.cwiseAbs().maxCoeff(&r, &k);
  F /= F.norm();
  return F(r, k) < 0 ? Matrix3d(-F) : F;
}

RenderedPair pair_geometry(const PairConfig& config) {
  RenderedPair out;
  out.camera1 = make_camera(config, false);
  out.camera2 = make_camera(config, true);
  out.F_true = fundamental_from_cameras(out.camera1, out.camera2);
  return out;
}

RenderedPair render_pair(const PairConfig& config) {
  const std::vector<Patch> scene = build_scene(config);
  RenderedPair out = pair_geometry(config);
  out.left = render_view(config, scene, out.camera1, 1);
  out.right = render_view(config, scene, out.camera2, 2);
  return out;
}

std::vector<Match> true_correspondences(const PairConfig& config, const RenderedPair& pair, int count) {
  const std::vector<Patch> scene = build_scene(config);
  const Vector3d C1 = pair.camera1.centre(), C2 = pair.camera2.centre();
  const SceneFromOrigin from1(scene, C1), from2(scene, C2);
  std::vector<Match> out;
  const int side = static_cast<int>(std::ceil(std::sqrt(4.0 * count)));  // over-sample: some are occluded
  for (int gy = 0; gy < side && static_cast<int>(out.size()) < count; ++gy)
    for (int gx = 0; gx < side && static_cast<int>(out.size()) < count; ++gx) {
      const std::uint32_t h = hash4(config.texture_seed, gx, gy, 99);
      const double u = (gx + unit(h)) * (config.width - 1) / side;
      const double v = (gy + unit(mix(h))) * (config.height - 1) / side;
      const Hit h1 = from1.cast(ray_direction(pair.camera1, u, v));
      if (h1.patch < 0) continue;
      const Vector3d X = C1 + h1.depth * ray_direction(pair.camera1, u, v);
      const Vector3d x2 = pair.camera2.K * (pair.camera2.R * X + pair.camera2.t);
      if (x2.z() <= 0) continue;
      const double u2 = x2.x() / x2.z(), v2 = x2.y() / x2.z();
      if (u2 < 0 || v2 < 0 || u2 > config.width - 1 || v2 > config.height - 1) continue;
      const Vector3d d2 = ray_direction(pair.camera2, u2, v2);
      const Hit h2 = from2.cast(d2);
      if (h2.patch < 0 || (C2 + h2.depth * d2 - X).norm() > 1e-6 * (X - C2).norm()) continue;  // occluded
      out.push_back({u, v, u2, v2});
    }
  return out;
}

cv::Mat render_scene_view(const PairConfig& config, const PinholeCamera& camera, std::uint32_t view) {
  return render_view(config, build_scene(config), camera, view);
}

}  // namespace lmhls::image
