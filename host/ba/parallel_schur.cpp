#include "host/ba/parallel_schur.hpp"

#include <algorithm>

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/matrix_free_product.hpp"
#include "hls/sba/opencv_camera.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/sba_layout.hpp"
#include "host/ba/run_cuts.hpp"
#include "host/ba/sba_kernels.hpp"

namespace lmhls::ba {
namespace {

// Work per task: enough that a task outweighs its hand-off (about a microsecond) many times over, few
// enough tasks that two to a few dozen threads share them evenly.
constexpr long kTermsPerRun = 1 << 15;
constexpr long kTilesPerRun = 1 << 11;
// At most this many runs of the product: each keeps a partial q over the cameras its tiles touch (up to
// all of them), so the runs' memory and the final sum stay within 64 x 9m words.
constexpr long kMaxProductRuns = 64;
constexpr long kCamerasPerSum = 1 << 9;
// At most this many point runs of the matrix-free product, each with a partial sum over all cameras (9m
// words): 16 x 9m words, and 16 runs for the threads to share.
constexpr long kMatrixFreeRuns = 16;

}  // namespace

template <class T, int C>
bool parallel_s_tiles(const Visibility& vis, WorkerPool& pool, const T* ustar, const T* y, const T* w, T* s) {
  using Mx = HostMaximaFor<C>;
  const std::vector<int> runs =
      cut(vis.num_pairs(), kTermsPerRun, [&](int p) { return 1L + vis.pair_ptr[p + 1] - vis.pair_ptr[p]; });
  return all_runs(pool, runs, [&](long p0, int count) {
    return sba::s_tile_engine<T, Mx::kCameras, Mx::kObs, Mx::kPairs, Mx::kTerms, C>(
               vis.m, count, vis.pair_cam.data() + 2 * p0, vis.pair_ptr.data() + p0, vis.term_y.data(),
               vis.term_w.data(), ustar, y, w, s + sba::u_block(C) * p0) == sba::SbaStatus::kOk;
  });
}

template <class T, int C>
ParallelTileProduct<T, C>::ParallelTileProduct(const Visibility& vis, WorkerPool& pool) : pool_(&pool) {
  const int m = vis.m, pairs = vis.num_pairs();
  run_begin_ = cut(pairs, std::max(kTilesPerRun, (pairs + kMaxProductRuns - 1) / kMaxProductRuns),
                   [](int) { return 1L; });
  const int runs = static_cast<int>(run_begin_.size()) - 1;
  long at = 0;
  for (int r = 0; r < runs; ++r) {
    int lo = m, hi = 0;
    for (int t = run_begin_[r]; t < run_begin_[r + 1]; ++t) {
      lo = std::min(lo, vis.pair_cam[2 * static_cast<std::size_t>(t)]);
      hi = std::max(hi, vis.pair_cam[2 * static_cast<std::size_t>(t) + 1] + 1);
    }
    if (lo > hi) lo = hi = 0;
    run_cam_begin_.push_back(lo);
    run_cam_end_.push_back(hi);
    for (int t = run_begin_[r]; t < run_begin_[r + 1]; ++t)
      for (int e = 0; e < 2; ++e) local_cam_.push_back(vis.pair_cam[2 * static_cast<std::size_t>(t) + e] - lo);
    partial_at_.push_back(at);
    at += static_cast<long>(C) * (hi - lo);
  }
  partial_.resize(static_cast<std::size_t>(at));
  sum_begin_ = cut(m, kCamerasPerSum, [](int) { return 1L; });
}

template <class T, int C>
void ParallelTileProduct<T, C>::operator()(const T* p, T* q) const {
  using Mx = HostMaximaFor<C>;
  constexpr int n = C;
  const int runs = static_cast<int>(run_begin_.size()) - 1;
  // Each run: tile_product over its tiles into its partial q, indexed from its first camera.
  pool_->run(runs, [&](int r) {
    const int lo = run_cam_begin_[r], t0 = run_begin_[r], count = run_begin_[r + 1] - t0;
    T* part = partial_.data() + partial_at_[r];
    sba::tile_product<T, Mx::kCameras, Mx::kPairs, C>(run_cam_end_[r] - lo, count,
                                                   local_cam_.data() + 2 * static_cast<std::size_t>(t0),
                                                   tiles_ + sba::u_block(C) * static_cast<long>(t0),
                                                   p + n * static_cast<long>(lo), part);
  });
  // q_x = the runs' partial q_x in run order (runs that do not reach x add nothing).
  pool_->run(static_cast<int>(sum_begin_.size()) - 1, [&](int u) {
    for (int x = sum_begin_[u]; x < sum_begin_[u + 1]; ++x) {
      T acc[n] = {};
      for (int r = 0; r < runs; ++r) {
        if (x < run_cam_begin_[r] || x >= run_cam_end_[r]) continue;
        const T* part = partial_.data() + partial_at_[r] + n * static_cast<long>(x - run_cam_begin_[r]);
        for (int i = 0; i < n; ++i) acc[i] += part[i];
      }
      for (int i = 0; i < n; ++i) q[n * static_cast<long>(x) + i] = acc[i];
    }
  });
}

template <class T, int C>
ParallelMatrixFreeProduct<T, C>::ParallelMatrixFreeProduct(const Visibility& vis, WorkerPool& pool)
    : vis_(&vis), pool_(&pool), acc_(static_cast<std::size_t>(C) * vis.m) {
  point_begin_ = cut(vis.n, std::max(kObsPerRun, (static_cast<long>(vis.nnz) + kMatrixFreeRuns - 1) / kMatrixFreeRuns),
                     [&](int i) { return 1L + vis.point_ptr[i + 1] - vis.point_ptr[i]; });
  camera_begin_ = camera_runs(vis);
  partial_.resize(acc_.size() * static_cast<std::size_t>(runs()));
}

template <class T, int C>
bool ParallelMatrixFreeProduct<T, C>::prepare(const T* ustar, const T* A, const T* B, const T* vinv, T* minv,
                                           const T* abp, bool invert) {
  using Mx = HostMaximaFor<C>;
  const Visibility& v = *vis_;
  ustar_ = ustar;
  vinv_ = vinv;
  const bool ok = all_runs(*pool_, camera_begin_, [&](long j0, int count) {
    const int* cam_ptr = v.cam_ptr.data() + j0;
    const T* u = ustar + sba::u_block(C) * j0;
    T* out = minv + sba::u_block(C) * j0;
    return (invert ? sba::schur_jacobi_matrix_free<T, Mx::kCameras, Mx::kPoints, Mx::kObs, C>(
                         count, cam_ptr, v.obs_point.data(), u, A, B, vinv, out)
                   : sba::schur_diagonal_blocks<T, Mx::kCameras, Mx::kPoints, Mx::kObs, C>(
                         count, cam_ptr, v.obs_point.data(), u, A, B, vinv, out)) == sba::SbaStatus::kOk;
  });
  abp_ = abp;
  return ok;
}

template <class T, int C>
void ParallelMatrixFreeProduct<T, C>::operator()(const T* p, T* q) const {
  using Mx = HostMaximaFor<C>;
  const Visibility& v = *vis_;
  const std::size_t words = acc_.size();
  pool_->run(runs(), [&](int r) {
    const long i0 = point_begin_[r];
    T* part = partial_.data() + words * r;
    std::fill(part, part + words, T(0));
    sba::matrix_free_point_pass<T, Mx::kCameras, Mx::kPoints, Mx::kObs, C>(point_begin_[r + 1] - point_begin_[r],
                                                                        v.point_ptr.data() + i0, v.point_cam.data(),
                                                                        abp_, vinv_ + sba::kVBlock * i0, p, part);
  });
  const int point_runs = runs();
  for_each_run(*pool_, camera_begin_, [&](long j0, int count) {
    T* acc = acc_.data();
    for (long x = C * j0; x < C * (j0 + count); ++x) {
      T sum = partial_[x];
      for (int u = 1; u < point_runs; ++u) sum += partial_[words * u + x];
      acc[x] = sum;
    }
    sba::matrix_free_camera_pass<T, Mx::kCameras, C>(count, ustar_ + sba::u_block(C) * j0, p + C * j0,
                                                  acc + C * j0, q + C * j0);
  });
}

#define LMHLS_PARALLEL_SCHUR(C)                                                                              \
  template bool parallel_s_tiles<float, C>(const Visibility&, WorkerPool&, const float*, const float*, const float*, \
                                           float*);                                                               \
  template bool parallel_s_tiles<double, C>(const Visibility&, WorkerPool&, const double*, const double*,          \
                                            const double*, double*);                                              \
  template class ParallelTileProduct<float, C>;                                                                   \
  template class ParallelTileProduct<double, C>;                                                                  \
  template class ParallelMatrixFreeProduct<float, C>;                                                             \
  template class ParallelMatrixFreeProduct<double, C>;
LMHLS_PARALLEL_SCHUR(sba::kCnp)
LMHLS_PARALLEL_SCHUR(sba::kOpencvCnp)
#undef LMHLS_PARALLEL_SCHUR

}  // namespace lmhls::ba
