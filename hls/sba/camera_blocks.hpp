// Algorithm 1, lines 4-5, by camera (seed §3.4): what camera j's observations give, in CCS order,
//   U_j = sum_i A_ij^T A_ij (9x9),   eps_a_j = sum_i A_ij^T eps_ij (9),   W_ij = A_ij^T B_ij (9x3 each),
// and each observation's point terms, the upper triangle of B_ij^T B_ij and B_ij^T eps_ij (9 scalars),
// which the point blocks (point_blocks.hpp) add up in point order into V_i and eps_b_i.
//
// Packed form: the camera-blocks tops (hls/tops/sba_camblocks_*). The flat kernels (compute_u, compute_w,
// compute_eps_a) read A three times; here each observation's Jacobian record (its B, eps and A in one
// run of words) is read once and feeds all three. A call takes a run of cameras (the camera runs of the
// Y and e tops: call_run_end over cam_ptr with kCameraRunCameras and kCameraRunObs); nothing of the
// problem is on chip but the call's observation counts and one camera's lanes, so a problem of any size
// is cut into calls (host/device/camera_blocks_top.hpp):
//   obs_count    per camera, its number of observations (32 bits), read once into an on-chip copy
//   jac          per observation (CCS order), its record: B (6), eps (2), A (18), kRecord words
//   w            out: W_ij, kBlock words per observation
//   pt           out: the observation's point terms, kPointTerm words
//   u            out: U_j, all 81 entries row-major, kTile words per camera
//   eps_a        out: eps_a_j, kCamera words per camera
// Schedule, per camera: one pipelined loop over its observations at II = kTermII, which writes W and the
// point terms and adds U's upper triangle (45) and A^T eps (9) into the FpuStructure lanes the template
// uses, rotating through registers (add_to_rotating_lanes: no lane chosen at run time on the adders'
// feedback path); then one
// loop folds the 54 sums in the template's lane order (so U and eps_a are the template's to the bit) and
// two store the words. A trip moves kRecord words in and kBlock and kPointTerm out on their bundles, so it
// needs at least max(kRecord, kBlock) clocks (float 2, double 4); DDR3 needs 7.1 clocks in float and 14.3
// in double for those bytes, so the loop shares its operators as many ways as the memory leaves free
// (memory_paced_ii): II 6 in float, 12 in double. The point terms' 18 multipliers cost no time here, and
// leave the point blocks adders only.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/call_runs.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/lane_schedules.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// One observation's Jacobian record: B_ij first, so that B and eps, what the point sums read, share the
// record's first word in double (8 scalars) and its first half-word in float; A_ij after them.
constexpr int kRecordB = 0;
constexpr int kRecordEps = kRecordB + kBBlock;
constexpr int kRecordA = kRecordEps + kMnp;
constexpr int kRecordScalars = kRecordA + kABlock;  // 26

// An observation's point terms: the upper triangle of B^T B (6), then B^T eps (3).
constexpr int kVUpper = kPnp * (kPnp + 1) / 2;  // 6
constexpr int kPointTermScalars = kVUpper + kPnp;  // 9

// Index of (r, c), r <= c, in the row-major upper triangle of an N x N matrix (GramUpperTerm's order).
constexpr int upper_index(int r, int c, int N) { return r * N - r * (r - 1) / 2 + (c - r); }

// Words of the packed streams for scalar T, and the observation loop's II.
template <class T>
struct CameraBlocksWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kRecord = words_per_block(kRecordScalars, kLanes);  // 2 (float), 4 (double)
  static constexpr int kBlock = words_per_block(kWBlock, kLanes);          // W_ij: 2, 4
  static constexpr int kTile = words_per_block(kUBlock, kLanes);           // U_j: 6, 11
  static constexpr int kCamera = words_per_block(kCnp, kLanes);            // eps_a_j: 1, 2
  static constexpr int kPointTerm = words_per_block(kPointTermScalars, kLanes);  // point terms: 1, 2
  static constexpr int kTermII =
      memory_paced_ii<Kc705Memory>(kRecord > kBlock ? kRecord : kBlock, Kintex7Fpu200<T>::kClockMHz,
                                   64L * (kRecord + kBlock + kPointTerm), 0);
};

// The sums a camera accumulates: U's upper triangle, then A^T eps.
constexpr int kUUpper = kCnp * (kCnp + 1) / 2;           // 45
constexpr int kCameraSums = kUUpper + kCnp;              // 54

// Packs observations first .. first + n - 1 of the host's flat A (18 each), B (6) and eps (2) into
// records of CameraBlocksWords<T>::kRecord words each. Host-side helper (testbenches, host drivers).
template <class T>
inline void pack_jacobian_records(long first, long n, const T A[], const T B[], const T eps[], AxiWord512<T> jac[]) {
  typedef CameraBlocksWords<T> Wd;
  T r[kRecordScalars];
PackRecords:
  for (long o = 0; o < n; ++o) {
    const long g = first + o;
  PackRecordB:
    for (int k = 0; k < kBBlock; ++k) r[kRecordB + k] = B[kBBlock * g + k];
  PackRecordEps:
    for (int k = 0; k < kMnp; ++k) r[kRecordEps + k] = eps[kMnp * g + k];
  PackRecordA:
    for (int k = 0; k < kABlock; ++k) r[kRecordA + k] = A[kABlock * g + k];
    pack_words<T, kRecordScalars, Wd::kRecord>(r, jac + static_cast<long>(Wd::kRecord) * o);
  }
}

// @param m            cameras of this call (<= MaxCameras)
// Returns kTooLarge (nothing written) if m or the counts' sum exceeds its maximum, else kOk.
template <class T, int MaxCameras, int MaxObs, class Fpu = Kintex7Fpu200<T>>
SbaStatus camera_blocks_packed(int m, const int obs_count[MaxCameras],
                               const AxiWord512<T> jac[MaxObs * CameraBlocksWords<T>::kRecord],
                               AxiWord512<T> w[MaxObs * CameraBlocksWords<T>::kBlock],
                               AxiWord512<T> pt[MaxObs * CameraBlocksWords<T>::kPointTerm],
                               AxiWord512<T> u[MaxCameras * CameraBlocksWords<T>::kTile],
                               AxiWord512<T> eps_a[MaxCameras * CameraBlocksWords<T>::kCamera]) {
  typedef CameraBlocksWords<T> Wd;
  constexpr int kLanes = Wd::kLanes;
  constexpr int kTermII = Wd::kTermII;  // pragma arguments: plain constexpr names (UG1399)
  constexpr int kAvgObs = MaxObs / MaxCameras;
  (void)kTermII;  // used by pragmas only
  (void)kAvgObs;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
  if (m < 0 || m > MaxCameras) return SbaStatus::kTooLarge;
  // Sizes first, so that nothing is written when one is out of range: one count per clock into the
  // on-chip copy.
  int counts[MaxCameras];
  if (!load_call_counts<MaxCameras, MaxObs>(obs_count, m, counts)) return SbaStatus::kTooLarge;
  long base = 0;
CameraBlocksPackedCameras:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCameras
    T acc[L][kCameraSums];
#pragma HLS ARRAY_PARTITION variable=acc complete dim=0
    clear_lanes<T, kCameraSums, L>(acc);
    int lane = 0;
  CameraBlocksPackedObs:
    for (int t = 0; t < counts[j]; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096 avg=kAvgObs
#pragma HLS PIPELINE II=kTermII
      const long o = base + t;
      T rec[kRecordScalars], wb[kWBlock], p[kPointTermScalars], v[kCameraSums];
#pragma HLS ARRAY_PARTITION variable=rec complete
#pragma HLS ARRAY_PARTITION variable=wb complete
#pragma HLS ARRAY_PARTITION variable=p complete
#pragma HLS ARRAY_PARTITION variable=v complete
      unpack_words<T, kRecordScalars, Wd::kRecord>(jac + static_cast<long>(Wd::kRecord) * o, rec);
      const T* a = rec + kRecordA;
      const T* b = rec + kRecordB;
      a_transpose_b(a, b, wb);
      pack_words<T, kWBlock, Wd::kBlock>(wb, w + static_cast<long>(Wd::kBlock) * o);
      const GramUpperTerm<T, kPnp> point_gram = {b};
      const GradientTerm<T, kPnp> point_grad = {b, rec + kRecordEps};
      point_gram(0, p);
      point_grad(0, p + kVUpper);
      pack_words<T, kPointTermScalars, Wd::kPointTerm>(p, pt + static_cast<long>(Wd::kPointTerm) * o);
      const GramUpperTerm<T, kCnp> gram = {a};
      const GradientTerm<T, kCnp> grad = {a, rec + kRecordEps};
      gram(0, v);
      grad(0, v + kUUpper);
      add_to_rotating_lanes<T, kCameraSums, L>(acc, v);
      lane = (lane == L - 1) ? 0 : lane + 1;
    }
    T sums[kCameraSums];
#pragma HLS ARRAY_PARTITION variable=sums complete
  CameraBlocksPackedFold:
    for (int e = 0; e < kCameraSums; ++e) {
#pragma HLS PIPELINE II=1
      sums[e] = fold_rotating_lane_entry<T, kCameraSums, L>(acc, lane, e);
    }
  CameraBlocksPackedStoreU:
    for (int q = 0; q < Wd::kTile; ++q) {
#pragma HLS PIPELINE II=1
      AxiWord512<T> word;
    CameraBlocksPackedStoreULanes:
      for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
        const int k = q * kLanes + l, r = k / kCnp, c = k % kCnp;
        word.v[l] = k < kUBlock ? sums[r <= c ? upper_index(r, c, kCnp) : upper_index(c, r, kCnp)] : T(0);
      }
      u[static_cast<long>(Wd::kTile) * j + q] = word;
    }
  CameraBlocksPackedStoreEps:
    for (int q = 0; q < Wd::kCamera; ++q) {
#pragma HLS PIPELINE II=1
      AxiWord512<T> word;
    CameraBlocksPackedStoreEpsLanes:
      for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
        const int r = q * kLanes + l;
        word.v[l] = r < kCnp ? sums[kUUpper + r] : T(0);
      }
      eps_a[static_cast<long>(Wd::kCamera) * j + q] = word;
    }
    base += counts[j];
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
