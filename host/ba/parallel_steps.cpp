#include "host/ba/parallel_steps.hpp"

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/matrix_free_product.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/opencv_camera.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/ba/run_cuts.hpp"
#include "host/ba/sba_kernels.hpp"

namespace lmhls::ba {

template <int C>
using Mx = HostMaximaFor<C>;

template <class T, class Camera>
ParallelSteps<T, Camera>::ParallelSteps(const Visibility& vis, WorkerPool& pool)
    : vis_(&vis),
      pool_(&pool),
      obs_begin_(observation_runs(vis)),
      point_begin_(point_runs(vis, FpuStructure<Kintex7Fpu200<T>>::kAccumulatorLanes)),
      camera_begin_(camera_runs(vis)) {}

template <class T, class Camera>
bool ParallelSteps<T, Camera>::jacobian(const T* cameras, const T* points, sba::JacobianMode mode, T* A, T* B) const {
  const Visibility& v = *vis_;
  return all_runs(*pool_, camera_begin_, [&](long j0, int count) {
    return sba::jacobian<T, Mx<C>::kCameras, Mx<C>::kPoints, Mx<C>::kObs, Camera>(count, v.n, v.cam_ptr.data() + j0,
                                                                 v.obs_point.data(), cameras + C * j0,
                                                                 points, mode, A, B) == sba::SbaStatus::kOk;
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::camera_blocks(const T* A, const T* B, const T* error, T* U, T* W, T* eps_a) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, camera_begin_, [&](long j0, int count) {
    sba::compute_u<T, Mx<C>::kCameras, Mx<C>::kObs, C>(count, v.cam_ptr.data() + j0, A, U + sba::u_block(C) * j0);
    sba::compute_eps_a<T, Mx<C>::kCameras, Mx<C>::kObs, C>(count, v.cam_ptr.data() + j0, A, error, eps_a + C * j0);
  });
  if (!W) return;
  for_each_run(*pool_, obs_begin_, [&](long o0, int count) {
    sba::compute_w<T, Mx<C>::kObs, C>(count, A + sba::a_block(C) * o0, B + sba::kBBlock * o0, W + sba::w_block(C) * o0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::point_blocks(const T* B, const T* error, T* V, T* eps_b) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, point_begin_, [&](long i0, int count) {
    sba::compute_v<T, Mx<C>::kPoints, Mx<C>::kObs>(count, v.point_ptr.data() + i0, v.point_obs.data(), B,
                                             V + sba::kVBlock * i0);
    sba::compute_eps_b<T, Mx<C>::kPoints, Mx<C>::kObs>(count, v.point_ptr.data() + i0, v.point_obs.data(), B, error,
                                                 eps_b + sba::kPnp * i0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::y_blocks(const T* W, const T* vinv, T* Y) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, obs_begin_, [&](long o0, int count) {
    sba::y_blocks<T, Mx<C>::kPoints, Mx<C>::kObs, C>(count, v.obs_point.data() + o0, W + sba::w_block(C) * o0, vinv,
                                            Y + sba::w_block(C) * o0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::reduced_rhs(const T* eps_a, const T* Y, const T* eps_b, T* e) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, camera_begin_, [&](long j0, int count) {
    sba::reduced_rhs<T, Mx<C>::kCameras, Mx<C>::kPoints, Mx<C>::kObs, C>(count, v.cam_ptr.data() + j0, v.obs_point.data(),
                                                             eps_a + C * j0, Y, eps_b, e + C * j0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::reduced_rhs_jacobian(const T* eps_a, const T* A, const T* B, const T* vinv, const T* eps_b,
                                            T* t, T* e) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, point_begin_, [&](long i0, int count) {
    sba::apply_v_inverse<T, Mx<C>::kPoints>(count, vinv + sba::kVBlock * i0, eps_b + sba::kPnp * i0,
                                         t + sba::kPnp * i0);
  });
  for_each_run(*pool_, camera_begin_, [&](long j0, int count) {
    sba::reduced_rhs_jacobian<T, Mx<C>::kCameras, Mx<C>::kPoints, Mx<C>::kObs, C>(count, v.cam_ptr.data() + j0,
                                                                      v.obs_point.data(), eps_a + C * j0, A,
                                                                      B, t, e + C * j0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::back_substitution(const T* W, const T* vinv, const T* eps_b, const T* delta_a,
                                         T* delta_b) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, point_begin_, [&](long i0, int count) {
    sba::back_substitution<T, Mx<C>::kPoints, Mx<C>::kCameras, Mx<C>::kObs, C>(
        count, v.point_ptr.data() + i0, v.point_obs.data(), v.obs_camera.data(), W, vinv + sba::kVBlock * i0,
        eps_b + sba::kPnp * i0, delta_a, delta_b + sba::kPnp * i0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::point_order(const T* A, const T* B, T* abp) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, obs_begin_, [&](long k0, int count) {
    sba::matrix_free_point_order<T, Mx<C>::kObs, C>(count, v.point_obs.data() + k0, A, B, abp + sba::j_block(C) * k0);
  });
}

template <class T, class Camera>
void ParallelSteps<T, Camera>::back_substitution_point_order(const T* abp, const T* vinv, const T* eps_b,
                                                     const T* delta_a, T* delta_b) const {
  const Visibility& v = *vis_;
  for_each_run(*pool_, point_begin_, [&](long i0, int count) {
    sba::back_substitution_point_order<T, Mx<C>::kPoints, Mx<C>::kCameras, Mx<C>::kObs, C>(
        count, v.point_ptr.data() + i0, v.point_cam.data(), abp, vinv + sba::kVBlock * i0, eps_b + sba::kPnp * i0,
        delta_a, delta_b + sba::kPnp * i0);
  });
}

template class ParallelSteps<float, sba::BalCamera>;
template class ParallelSteps<double, sba::BalCamera>;
template class ParallelSteps<float, sba::OpencvCamera>;
template class ParallelSteps<double, sba::OpencvCamera>;
template class ParallelSteps<float, sba::OpencvFisheyeCamera>;
template class ParallelSteps<double, sba::OpencvFisheyeCamera>;

}  // namespace lmhls::ba
