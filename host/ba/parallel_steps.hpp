// The per-observation, per-camera and per-point steps of Algorithm 1 split between threads with the bits of
// one kernel call: the Jacobian (line 3), U, V, W (4), eps_a, eps_b (5), Y (9), e (11) and the back
// substitution (13), and e and the back substitution from A and B for the matrix-free solve (no W, no Y).
//
// Each output of these kernels -- a block of one observation, the sum of one camera's observations, the sum
// of one point's -- is computed by one loop iteration from inputs it shares with no other, in an order that
// depends on nothing but its own list. So the observations, the cameras and the points are cut into runs
// (points at multiples of the lane count, the kernels' point groups), every run is the kernel on its range
// (the range's arrays offset, the arrays indexed through the observation lists left whole), and the result
// is the kernel's over the whole problem, bit for bit, whatever the number of runs or threads. The runs are
// cut by the data, never by the thread count (host/common/worker_pool.hpp).
#pragma once

#include <vector>

#include "hls/sba/jacobian.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {

// Camera: the camera model (hls/sba/jacobian.hpp's BalCamera, hls/sba/opencv_camera.hpp); its blocks are
// C = Camera::kParams wide (A: 2C words per observation, U: C^2 per camera, W: 3C per observation).
template <class T, class Camera = sba::BalCamera>
class ParallelSteps {
 public:
  static constexpr int C = Camera::kParams;
  ParallelSteps(const Visibility& vis, WorkerPool& pool);
  // A (2C words) and B (6) per observation; false if a block is not finite.
  bool jacobian(const T* cameras, const T* points, sba::JacobianMode mode, T* A, T* B) const;
  // By camera: U (C^2 per camera), eps_a (C per camera) from the weighted errors, W (3C per observation;
  // not formed when W is null).
  void camera_blocks(const T* A, const T* B, const T* error, T* U, T* W, T* eps_a) const;
  // By point: V (9 per point), eps_b (3 per point).
  void point_blocks(const T* B, const T* error, T* V, T* eps_b) const;
  // Y = W V*^-1 per observation.
  void y_blocks(const T* W, const T* vinv, T* Y) const;
  // e = eps_a - sum Y eps_b per camera.
  void reduced_rhs(const T* eps_a, const T* Y, const T* eps_b, T* e) const;
  // e = eps_a - sum A^T (B t) per camera, t = V*^-1 eps_b per point (3 per point, computed into t): the
  // same e without Y.
  void reduced_rhs_jacobian(const T* eps_a, const T* A, const T* B, const T* vinv, const T* eps_b, T* t, T* e) const;
  // delta_b = V*^-1 (eps_b - sum W^T delta_a) per point.
  void back_substitution(const T* W, const T* vinv, const T* eps_b, const T* delta_a, T* delta_b) const;
  // A and B (camera order) in point order into abp (kJBlock words per observation): the matrix-free solve's
  // W, once per linearisation (sba::matrix_free_point_order).
  void point_order(const T* A, const T* B, T* abp) const;
  // The same with W^T delta_a = B^T (A delta_a) from A and B in point order (abp, kJBlock per observation;
  // no W).
  void back_substitution_point_order(const T* abp, const T* vinv, const T* eps_b, const T* delta_a,
                                     T* delta_b) const;

 private:
  const Visibility* vis_;
  WorkerPool* pool_;
  std::vector<int> obs_begin_;     // run r holds observations obs_begin_[r] .. obs_begin_[r + 1] - 1,
  std::vector<int> point_begin_;   // points point_begin_[r] .. point_begin_[r + 1] - 1
  std::vector<int> camera_begin_;  // or cameras camera_begin_[r] .. camera_begin_[r + 1] - 1
};

}  // namespace lmhls::ba
