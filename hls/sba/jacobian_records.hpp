// Algorithm 1, lines 1-3, packed (seed §3.2-3.3): the evaluation and linearisation the Jacobian tops
// synthesize (hls/tops/sba_jacobian_*), in one pass. Per observation it projects the point, forms the error
// eps = x - x^ and adds its cost term, 1/2 |eps|^2 or 1/2 rho(|eps|^2) (projection_error.hpp, robust_loss.hpp),
// into the call's cost; forms the analytic blocks A (2x9) and B (2x3) of jacobian.hpp, and under a robust loss
// scales eps, A and B by sqrt(rho'(|eps|^2)) (the IRLS form of the Gauss-Newton correction); and writes them
// as the observation's Jacobian record, B, eps, A (camera_blocks.hpp), the camera-blocks tops' input.
//
// Why one pass. The LM evaluates the cost of every candidate and linearises only at an accepted one, where the
// linearisation is a function of the same parameters: the records of the evaluation are the linearisation's.
// So each LM step costs one pass (the candidate's), its records kept when the step is accepted and dropped
// when it is not, and the camera-blocks top reads them from DDR: the host moves no A or B.
//
// A call takes a run of cameras (call_run_end over cam_ptr, kCameraRunCameras / kCameraRunObs, the runs of
// the other camera-side tops) and the points its observations see, renumbered 0 .. np - 1 by the host
// (host/device/jacobian_top.hpp). Streams:
//   obs_count    per camera, its number of observations (32 bits), read once into an on-chip copy
//   obs_point    per observation (CCS order), its point in the call (32 bits)
//   cameras      a_j, kCamera words per camera (the 9 BAL parameters), read once per camera
//   points       b_i, one word per point of the call, gathered by observation
//   measured     x_ij, one ObservedPoint (2 scalars: 64 bits in float, 128 in double) per observation
//   jac          out: the record, kRecord words per observation
//   cost         out: the call's cost (CostSum, one 64-bit word), its lanes folded as projection_error folds
// Schedule, per camera: a prologue computes R and J_l (camera_frame: one sine, cosine and square root),
// then one pipelined loop over the camera's observations at II = TermII. A trip moves kRecord words out
// over one bundle, so it needs at least kRecord clocks (float 2, double 4); DDR3 needs 6.0 clocks in float
// and 9.0 in double for its bytes (the record, the measurement, the point index, the point's gather as a
// whole DRAM burst), so the loop shares its operators as many ways as the memory leaves free
// (memory_paced_ii, a multiple of kRecord): II 4 in float, 8 in double, JacobianWords::kPacedII. A top may
// take a larger multiple of kRecord (its row's TermII) to share them further: the design's DSP48 are shared
// with the S-tile engine, and the hardware model chooses both together (host/ba/hw_model.cpp).
//
// Every value is computed by the same functions in the same order as the template path (projection_error,
// jacobian with JacobianMode::kAnalytic, robust_weights), so the records are the template's to the bit; a
// loss of kNone multiplies by sqrt(1) = 1, which changes no bit. The cost is summed per call (the template
// sums the whole problem on one set of lanes), so a problem of several calls gets the sum of the calls'
// costs: equal to the template's within the rounding of a sum of that many terms.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/common/robust_loss.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/call_runs.hpp"
#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/cost_sum.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/robust_loss.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// One measured image point on its own narrow bundle: an aggregate of two scalars, one AXI word of 64 bits
// (float) or 128 bits (double), so that the observation loop reads one word per trip in order.
template <class T>
struct alignas(2 * sizeof(T)) ObservedPoint {
  T v[kMnp];
};

// Words of the packed streams for scalar T, and the observation loop's II.
template <class T>
struct JacobianWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kRecord = CameraBlocksWords<T>::kRecord;      // 2 (float), 4 (double)
  static constexpr int kCamera = words_per_block(kCnp, kLanes);      // a_j: 1, 2
  static constexpr int kPoint = words_per_block(kPnp, kLanes);       // b_i: 1
  static constexpr int kMeasuredBits = 8 * static_cast<int>(sizeof(ObservedPoint<T>));  // 64, 128
  // The fastest II the memory allows (the observation loop's II is the top's TermII, a multiple of kRecord:
  // larger shares the operators more ways, fewer DSP48 for a slower pass).
  static constexpr int kPacedII =
      memory_paced_ii<Kc705Memory>(kRecord, Kintex7Fpu200<T>::kClockMHz,
                                   64L * kRecord + static_cast<long>(sizeof(ObservedPoint<T>)) + 4,
                                   gather_bytes<Kc705Memory>(1, 64L * kPoint));
};

// The observation's record: eps = x - x^, A and B of the camera whose frame is given, all three times
// sqrt(rho'(|eps|^2)); s gets |eps|^2 before the weight, the cost term's argument.
template <class T>
inline void jacobian_record(const T cam[kCnp], const CameraFrame<T>& frame, const T X[kPnp], const T x[kMnp],
                            RobustLoss loss, T loss_scale, T rec[kRecordScalars], T& s) {
#pragma HLS INLINE
  T* b = rec + kRecordB;
  T* a = rec + kRecordA;
  T* e = rec + kRecordEps;
  // x^ of the same projection: project_rotated computes it as projection_error does (the same rotation,
  // sums and products in the same order).
  Projection<T> pr;
  jacobian_blocks_analytic(cam, frame, X, a, b, pr);
  e[0] = x[0] - pr.x[0];
  e[1] = x[1] - pr.x[1];
  s = e[0] * e[0] + e[1] * e[1];
  const T w = hls_sqrt(robust_weight(loss, s, loss_scale));
RecordWeight:
  for (int k = 0; k < kRecordScalars; ++k) {
#pragma HLS UNROLL
    rec[k] *= w;
  }
}

// @param m           cameras of this call (<= MaxCameras)
// @param np          points of this call (points holds np words); every observation's point must be below it
// @param loss        RobustLoss as int (0 none, 1 Huber, 2 Cauchy), loss_scale its c
// Returns kTooLarge (nothing written) if m, np or the counts' sum exceeds its maximum or loss is not a
// RobustLoss; kBadLayout if an observation names a point outside np (the access is clamped, never outside
// the arrays); else the cost's status as the template's evaluation gives it: kNonFinite if an error is not
// finite (a point on a camera's principal plane) or a robust cost is not, kCostOverflow if every squared
// error is finite but their sum is not (no loss), kOk. The records are written in every case but the first.
template <class T, int MaxCameras, int MaxObs, int MaxPoints, int TermII = JacobianWords<T>::kPacedII,
          class CostFpu = Kintex7Fpu200<CostSum>>
SbaStatus jacobian_records_packed(int m, int np, const int obs_count[MaxCameras], const int obs_point[MaxObs],
                                  const AxiWord512<T> cameras[MaxCameras * JacobianWords<T>::kCamera],
                                  const AxiWord512<T> points[MaxPoints * JacobianWords<T>::kPoint],
                                  const ObservedPoint<T> measured[MaxObs], int loss, T loss_scale,
                                  AxiWord512<T> jac[MaxObs * JacobianWords<T>::kRecord], CostSum cost[1]) {
  typedef JacobianWords<T> Wd;
  static_assert(Wd::kPoint == 1, "b_i fits one word");
  static_assert(TermII >= Wd::kRecord && TermII % Wd::kRecord == 0, "a multiple of the record's words");
  constexpr int kTermII = TermII;  // pragma arguments: plain constexpr names (UG1399)
  constexpr int kAvgObs = MaxObs / MaxCameras;
  (void)kTermII;  // used by pragmas only
  (void)kAvgObs;
  if (m < 0 || m > MaxCameras || np < 0 || np > MaxPoints || loss < 0 || loss > 2) return SbaStatus::kTooLarge;
  const RobustLoss kind = static_cast<RobustLoss>(loss);
  int counts[MaxCameras];
  if (!load_call_counts<MaxCameras, MaxObs>(obs_count, m, counts)) return SbaStatus::kTooLarge;
  LaneAccumulator<CostSum, FpuStructure<CostFpu>::kAccumulatorLanes> acc;
#pragma HLS ARRAY_PARTITION variable=acc.lane complete dim=0
  acc.clear();
  bool bad = false, finite = true;
  int base = 0;
JacobianPackedCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
    T cam[kCnp];
#pragma HLS ARRAY_PARTITION variable=cam complete
  JacobianPackedLoadCamera:
    for (int q = 0; q < Wd::kCamera; ++q) {
#pragma HLS PIPELINE II=1
      const AxiWord512<T> word = cameras[static_cast<long>(Wd::kCamera) * j + q];
    JacobianPackedLoadCameraLanes:
      for (int l = 0; l < Wd::kLanes; ++l) {
#pragma HLS UNROLL
        const int k = q * Wd::kLanes + l;
        if (k < kCnp) cam[k] = word.v[l];
      }
    }
    CameraFrame<T> frame;
    camera_frame(cam, frame);
  JacobianPackedObs:
    for (int t = 0; t < counts[j]; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096 avg=kAvgObs
#pragma HLS PIPELINE II=kTermII
      const int o = base + t;
      const int i = obs_point[o];
      const bool ok = i >= 0 && i < np;
      bad = bad || !ok;
      T X[kPnp], rec[kRecordScalars], sq;
#pragma HLS ARRAY_PARTITION variable=X complete
#pragma HLS ARRAY_PARTITION variable=rec complete
      unpack_words<T, kPnp, 1>(points + (ok ? i : 0), X);
      const ObservedPoint<T> x = measured[o];
      jacobian_record(cam, frame, X, x.v, kind, loss_scale, rec, sq);
      pack_words<T, kRecordScalars, Wd::kRecord>(rec, jac + static_cast<long>(Wd::kRecord) * o);
      // The cost term as the template's evaluation forms it: the squared error (projection_error) or its
      // robust rho (robust_cost), in CostSum.
      finite = finite && hls_isfinite(sq);
      acc.add(kind == RobustLoss::kNone ? CostSum(sq) : CostSum(robust_rho<kSbaCauchyLog>(kind, sq, loss_scale)));
    }
    base += counts[j];
  }
  const CostSum total = CostSum(0.5) * acc.sum();
JacobianPackedStoreCost:
  for (int q = 0; q < 1; ++q) {
#pragma HLS PIPELINE II=1
    cost[q] = total;
  }
  if (bad) return SbaStatus::kBadLayout;
  if (!finite) return SbaStatus::kNonFinite;
  if (hls_isfinite(total)) return SbaStatus::kOk;
  return kind == RobustLoss::kNone ? SbaStatus::kCostOverflow : SbaStatus::kNonFinite;
}

}  // namespace sba
}  // namespace lmhls
