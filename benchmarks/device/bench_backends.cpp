// CPU time of the csim backend against the template path, side by side in one run (the goal: csim at
// most 2x the template on the RFM; the difference is the packing into the top's port words and the top's
// own instance of the kernel). Per configuration, RUNS interleaved pairs of runs (template, then csim, so
// both see the same machine state); the figures are medians, the ratio is of the medians.
//   bench_backends [RUNS]     (default 41)
// RFM: each shipped top's arch and precision, at 96 matches (the bundled sample's size) and at the top's
// maximum of 1024. S tiles: one step's tiles of a 150-camera banded problem (3 calls of the 64-camera top)
// against the flat engine at TermII 1 (the template's). Back substitution: one step's delta_b of a
// 60-camera banded problem of 9000 points (3 calls of the 4096-point top) against the flat kernel. Right-hand
// side and Y blocks: one step's e and Y of a 4500-camera problem (2 camera runs of at most 4096) against the
// flat kernels. Inverses: one step's V*^-1 of 300000 points (2 calls of the 262144-point top).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hls/sba/augment.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/projection_error.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/device/back_sub_top.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/point_blocks_top.hpp"
#include "host/device/rfm_top.hpp"
#include "host/device/s_tile_top.hpp"
#include "host/device/v_inverse_top.hpp"
#include "host/device/y_blocks_top.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

using Clock = std::chrono::steady_clock;

template <class F>
double seconds(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void row(const std::string& what, const std::vector<double>& t, const std::vector<double>& c) {
  const double mt = median(t), mc = median(c);
  std::printf("%-44s template %9.1f us  csim %9.1f us  csim/template %5.2f\n", what.c_str(), 1e6 * mt, 1e6 * mc,
              mc / mt);
}

// RUNS interleaved pairs: the template path, then the csim path, each timed; one row of their medians.
template <class Template, class Csim>
void compare(const std::string& what, int runs, Template&& on_template, Csim&& on_csim) {
  std::vector<double> tt, tc;
  for (int r = 0; r < runs; ++r) {
    tt.push_back(seconds(on_template));
    tc.push_back(seconds(on_csim));
  }
  row(what, tt, tc);
}

// bench(0.0f), then bench(0.0): one configuration in float, then in double.
template <class Bench>
void in_both_precisions(Bench&& bench) {
  bench(0.0f);
  bench(0.0);
}

lmhls::ba::Visibility synthetic_layout(int cameras, int points, int min_views, int max_views) {
  lmhls::ba::SyntheticOptions o;
  o.cameras = cameras;
  o.points = points;
  o.min_views = min_views;
  o.max_views = max_views;
  return lmhls::ba::build_visibility(lmhls::ba::make_synthetic(o).initial);
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 41;
  std::printf("bench_backends: %d interleaved runs per configuration, medians\n", runs);
  for (const lmhls::device::RfmTop& top : lmhls::device::shipped_rfm_tops()) {
    for (const int n : {96, top.max_matches}) {
      lmhls::TwoViewSpec spec;
      spec.matches = n;
      spec.seed = 3;
      const lmhls::TwoView v = lmhls::make_two_view(spec);
      const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(v.noisy);
      lmhls::RefineOptions t;
      t.arch = top.arch;
      t.precision = top.single_precision ? lmhls::Precision::kFloat : lmhls::Precision::kDouble;
      lmhls::RefineOptions c = t;
      c.device.backend = lmhls::device::Backend::kCsim;
      compare(std::string(top.name) + ", " + std::to_string(n) + " matches", runs,
              [&] { lmhls::refine_fundamental(v.noisy, F0, t); }, [&] { lmhls::refine_fundamental(v.noisy, F0, c); });
    }
  }
  {
    const lmhls::ba::Visibility vis = synthetic_layout(150, 3000, lmhls::ba::SyntheticOptions().min_views, 8);
    in_both_precisions([&](auto zero) {
      using T = decltype(zero);
      std::vector<T> u(81 * static_cast<std::size_t>(vis.m), T(0.5)), y(27 * static_cast<std::size_t>(vis.nnz), T(0.25));
      std::vector<T> w(y.size(), T(0.125)), s(81 * static_cast<std::size_t>(vis.num_pairs()));
      lmhls::device::DeviceOptions d;
      d.backend = lmhls::device::Backend::kCsim;
      lmhls::device::STileDevice<T> dev(d, {vis.m, vis.cam_ptr, vis.pair_cam, vis.pair_ptr, vis.term_y, vis.term_w});
      // Both sides damp U (the top as it loads a row, the template path by augment_blocks first).
      const lmhls::sba::Damping<T> damping{T(1e-3), lmhls::sba::DampingMode::kDiagonal, T(1e-6), T(1e30)};
      std::vector<T> ustar(u.size());
      compare(std::string(dev.top().name) + ", 150 cameras (" + std::to_string(dev.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::augment_blocks<T, 256, 9>(vis.m, u.data(), damping.mu, damping.mode, damping.lo, damping.hi,
                                                      ustar.data());
                lmhls::sba::s_tile_engine<T, 256, 1 << 16, 1 << 14, 1 << 18>(
                    vis.m, vis.num_pairs(), vis.pair_cam.data(), vis.pair_ptr.data(), vis.term_y.data(),
                    vis.term_w.data(), ustar.data(), y.data(), w.data(), s.data());
              },
              [&] { dev.run(u.data(), damping, y.data(), w.data(), s.data()); });
    });
  }
  {
    const lmhls::ba::Visibility vis = synthetic_layout(60, 9000, lmhls::ba::SyntheticOptions().min_views, 8);
    in_both_precisions([&](auto zero) {
      using T = decltype(zero);
      std::vector<T> w(27 * static_cast<std::size_t>(vis.nnz), T(0.125)), vinv(9 * static_cast<std::size_t>(vis.n), T(0.5));
      std::vector<T> eps_b(3 * static_cast<std::size_t>(vis.n), T(0.25)), da(9 * static_cast<std::size_t>(vis.m), T(0.75));
      std::vector<T> db(eps_b.size());
      lmhls::device::DeviceOptions d;
      d.backend = lmhls::device::Backend::kCsim;
      lmhls::device::BackSubDevice<T> dev(d, {vis.m, vis.n, vis.point_ptr, vis.point_obs, vis.obs_camera});
      compare(std::string(dev.top().name) + ", 9000 points (" + std::to_string(dev.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::back_substitution<T, 1 << 14, 64, 1 << 17>(vis.n, vis.point_ptr.data(),
                                                                       vis.point_obs.data(), vis.obs_camera.data(),
                                                                       w.data(), vinv.data(), eps_b.data(), da.data(),
                                                                       db.data());
              },
              [&] { dev.run(w.data(), vinv.data(), eps_b.data(), da.data(), db.data()); });
    });
  }
  {
    const lmhls::ba::Visibility vis = synthetic_layout(4500, 9000, 2, 3);
    in_both_precisions([&](auto zero) {
      using T = decltype(zero);
      std::vector<T> ea(9 * static_cast<std::size_t>(vis.m), T(0.5)), y(27 * static_cast<std::size_t>(vis.nnz), T(0.25));
      std::vector<T> eb(3 * static_cast<std::size_t>(vis.n), T(0.125)), e(ea.size());
      lmhls::device::DeviceOptions d;
      d.backend = lmhls::device::Backend::kCsim;
      lmhls::device::ERhsDevice<T> dev(d, {vis.m, vis.cam_ptr, vis.obs_point});
      compare(std::string(dev.top().name) + ", 4500 cameras (" + std::to_string(dev.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::reduced_rhs<T, 1 << 13, 1 << 14, 1 << 16>(vis.m, vis.cam_ptr.data(), vis.obs_point.data(),
                                                                       ea.data(), y.data(), eb.data(), e.data());
              },
              [&] { dev.run(ea.data(), y.data(), eb.data(), e.data()); });
    });
    in_both_precisions([&](auto zero) {
      // The evaluation and linearisation: the template's projection_error, jacobian and record packing (what
      // the adjuster's evaluate and linearize do) against the top's one pass.
      using T = decltype(zero);
      const std::size_t nnz = static_cast<std::size_t>(vis.nnz), m = static_cast<std::size_t>(vis.m);
      std::vector<T> cams(9 * m), pts(3 * static_cast<std::size_t>(vis.n)), meas(2 * nnz, T(1));
      for (std::size_t j = 0; j < m; ++j) {
        const T c[9] = {T(0.01) * T(j % 7), T(0.02), T(-0.01), T(0.1), T(-0.1), T(-6), T(600), T(0.01), T(-0.001)};
        std::copy(c, c + 9, cams.begin() + 9 * static_cast<long>(j));
      }
      for (std::size_t k = 0; k < pts.size(); ++k) pts[k] = T(static_cast<double>(k % 17) / 17.0 - 0.5);
      std::vector<T> pred(2 * nnz), err(2 * nnz), A(18 * nnz), B(6 * nnz);
      std::vector<lmhls::AxiWord512<T>> flat(nnz * lmhls::sba::CameraBlocksWords<T>::kRecord);
      lmhls::device::DeviceOptions d;
      d.backend = lmhls::device::Backend::kCsim;
      lmhls::device::JacobianDevice<T> dev(d, {vis.m, vis.cam_ptr, vis.obs_point}, meas.data());
      lmhls::device::ResidentArray<lmhls::AxiWord512<T>> records = dev.new_records();
      compare(std::string(dev.top().name) + ", 4500 cameras (" + std::to_string(dev.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::CostSum cost = 0;
                lmhls::sba::projection_error<T, 1 << 13, 1 << 14, 1 << 16>(
                    vis.m, vis.n, vis.cam_ptr.data(), vis.obs_point.data(), cams.data(), pts.data(), meas.data(),
                    pred.data(), err.data(), &cost);
                lmhls::sba::jacobian<T, 1 << 13, 1 << 14, 1 << 16>(vis.m, vis.n, vis.cam_ptr.data(), vis.obs_point.data(),
                                                                   cams.data(), pts.data(),
                                                                   lmhls::sba::JacobianMode::kAnalytic, A.data(), B.data());
                lmhls::sba::pack_jacobian_records<T>(0, vis.nnz, A.data(), B.data(), err.data(), flat.data());
              },
              [&] {
                lmhls::sba::CostSum cost = 0;
                dev.run(cams.data(), pts.data(), lmhls::RobustLoss::kNone, T(1), records, &cost);
              });
    });
    in_both_precisions([&](auto zero) {
      using T = decltype(zero);
      const std::size_t nnz = static_cast<std::size_t>(vis.nnz), m = static_cast<std::size_t>(vis.m);
      std::vector<T> A(18 * nnz, T(0.25)), B(6 * nnz, T(0.5)), err(2 * nnz, T(0.125));
      std::vector<T> U(81 * m), W(27 * nnz), ea(9 * m);
      lmhls::device::DeviceOptions d;
      d.backend = lmhls::device::Backend::kCsim;
      lmhls::device::CameraBlocksDevice<T> dev(d, {vis.m, vis.cam_ptr, vis.obs_point});
      compare(std::string(dev.top().name) + ", 4500 cameras (" + std::to_string(dev.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::compute_u<T, 1 << 13, 1 << 16>(vis.m, vis.cam_ptr.data(), A.data(), U.data());
                lmhls::sba::compute_w<T, 1 << 16>(vis.nnz, A.data(), B.data(), W.data());
                lmhls::sba::compute_eps_a<T, 1 << 13, 1 << 16>(vis.m, vis.cam_ptr.data(), A.data(), err.data(),
                                                               ea.data());
              },
              [&] { dev.run(A.data(), B.data(), err.data(), U.data(), W.data(), ea.data()); });
      dev.run(A.data(), B.data(), err.data(), U.data(), W.data(), ea.data());
      std::vector<T> V(9 * static_cast<std::size_t>(vis.n)), eb(3 * static_cast<std::size_t>(vis.n));
      lmhls::device::PointBlocksDevice<T> pts(d, {vis.n, vis.point_ptr, vis.point_obs});
      compare(std::string(pts.top().name) + ", 9000 points (" + std::to_string(pts.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::compute_v<T, 1 << 14, 1 << 16>(vis.n, vis.point_ptr.data(), vis.point_obs.data(), B.data(),
                                                           V.data());
                lmhls::sba::compute_eps_b<T, 1 << 14, 1 << 16>(vis.n, vis.point_ptr.data(), vis.point_obs.data(),
                                                               B.data(), err.data(), eb.data());
              },
              [&] { pts.run(dev.point_terms(), V.data(), eb.data()); });
    });
    in_both_precisions([&](auto zero) {
      using T = decltype(zero);
      std::vector<T> w(27 * static_cast<std::size_t>(vis.nnz), T(0.25)), vinv(9 * static_cast<std::size_t>(vis.n), T(0.5));
      std::vector<T> y(w.size());
      lmhls::device::DeviceOptions d;
      d.backend = lmhls::device::Backend::kCsim;
      lmhls::device::YBlocksDevice<T> dev(d, {vis.m, vis.cam_ptr, vis.obs_point});
      compare(std::string(dev.top().name) + ", 4500 cameras (" + std::to_string(dev.calls()) + " calls)", runs,
              [&] {
                lmhls::sba::y_blocks<T, 1 << 14, 1 << 16>(vis.nnz, vis.obs_point.data(), w.data(), vinv.data(),
                                                          y.data());
              },
              [&] { dev.run(w.data(), vinv.data(), y.data()); });
    });
  }
  in_both_precisions([&](auto zero) {
    using T = decltype(zero);
    const int n = 300000;
    std::vector<T> vs(9 * static_cast<std::size_t>(n), T(0.125)), vi(vs.size());
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) vs[9 * static_cast<std::size_t>(i) + 4 * d] = T(2);
    lmhls::device::DeviceOptions d;
    d.backend = lmhls::device::Backend::kCsim;
    lmhls::device::VInverseDevice<T> dev(d, n);
    // Both sides damp V (the top as it reads a block, the template path by augment_blocks first).
    const lmhls::sba::Damping<T> damping{T(1e-3), lmhls::sba::DampingMode::kDiagonal, T(1e-6), T(1e30)};
    std::vector<T> vstar(vs.size());
    compare(std::string(dev.top().name) + ", 300000 points (" + std::to_string(dev.calls()) + " calls)", runs,
            [&] {
              lmhls::sba::augment_blocks<T, 1 << 19, 3>(n, vs.data(), damping.mu, damping.mode, damping.lo, damping.hi,
                                                        vstar.data());
              lmhls::sba::v_inverse<T, 1 << 19>(n, vstar.data(), vi.data());
            },
            [&] { dev.run(vs.data(), damping, vi.data()); });
  });
  return 0;
}
