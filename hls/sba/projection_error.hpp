// Algorithm 1, lines 1-2 (seed §3.2): predicted projections x^_ij = Q(a_j, b_i) and errors
// eps_ij = x_ij - x^_ij for every observation, plus the cost 1/2 sum |eps_ij|^2 (the value Ceres reports).
//
// One camera tile at a time (the seed's CUDA block per camera): the camera's parameters are loaded once,
// then its observations stream through a pipeline at one per clock. The cost is accumulated in double
// whatever T is (cost_sum.hpp says why), in interleaved partial sums as many as the double adder's latency,
// so the adder never stalls the loop.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/cost_sum.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// @tparam MaxCameras, MaxPoints, MaxObs  capacities of the arrays (runtime m, n, nnz must not exceed them)
// @tparam CostFpu  FPU table of the cost's double adder (its latency sets the lanes)
// @tparam Camera  the camera model (jacobian.hpp: BalCamera, opencv_camera.hpp)
// measured/predicted/error hold 2 values per observation in CCS order. Returns kNonFinite if any
// prediction is not finite (a point on a camera's principal plane), kTooLarge on a size overflow.
template <class T, int MaxCameras, int MaxPoints, int MaxObs, class CostFpu = Kintex7Fpu200<CostSum>,
          class Camera = BalCamera>
SbaStatus projection_error(int m, int n, const int cam_ptr[MaxCameras + 1], const int obs_point[MaxObs],
                           const T cameras[MaxCameras * Camera::kParams], const T points[MaxPoints * kPnp],
                           const T measured[MaxObs * kMnp], T predicted[MaxObs * kMnp],
                           T error[MaxObs * kMnp], CostSum* cost) {
  if (m < 0 || m > MaxCameras || n < 0 || n > MaxPoints || cam_ptr[m] > MaxObs) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<CostFpu>::kAccumulatorLanes;
  LaneAccumulator<CostSum, L> acc;
#pragma HLS ARRAY_PARTITION variable=acc.lane complete dim=0
  acc.clear();
  bool finite = true;
ProjectionCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=2 max=MaxCameras
    const T* cam = cameras + Camera::kParams * j;
    typename Camera::template Frame<T> frame;
    Camera::frame(cam, frame);
  ProjectionObservations:
    for (int o = cam_ptr[j]; o < cam_ptr[j + 1]; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
      T x[kMnp];
      Camera::project(cam, frame, points + kPnp * obs_point[o], x);
      const T x0 = x[0];
      const T x1 = x[1];
      predicted[2 * o] = x0;
      predicted[2 * o + 1] = x1;
      const T e0 = measured[2 * o] - x0;
      const T e1 = measured[2 * o + 1] - x1;
      error[2 * o] = e0;
      error[2 * o + 1] = e1;
      const T sq = e0 * e0 + e1 * e1;
      finite = finite && hls_isfinite(sq);
      acc.add(CostSum(sq));
    }
  }
  *cost = CostSum(0.5) * acc.sum();
  // Every term can be finite and their sum still overflow (two residuals of 1.3e154 px in double:
  // each square is 1.7e308, the sum is inf), so the sum is checked as well (found by fuzz_ba_kernel). That
  // case has its own status: the errors are all finite, and a robust cost of them may be finite.
  if (!finite) return SbaStatus::kNonFinite;
  return hls_isfinite(*cost) ? SbaStatus::kOk : SbaStatus::kCostOverflow;
}

}  // namespace sba
}  // namespace lmhls
