// Algorithm 1, line 9: Y_ij = W_ij V*_i^-1 (9x3 times 3x3) for every observation, independent blocks at
// one per clock (the seed's Y kernel, §3.5).
#pragma once

#include "hls/fpu/fpu_traits.hpp"
#include "hls/fpu/memory_model.hpp"
#include "hls/sba/call_runs.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

// y = w vi for one 9x3 block w and one point's 3x3 V*^-1 (both row-major).
template <class T, int Cnp = kCnp>
inline void w_times_vinv(const T w[w_block(Cnp)], const T vi[kVBlock], T y[w_block(Cnp)]) {
#pragma HLS INLINE
YRows:
  for (int r = 0; r < Cnp; ++r) {
#pragma HLS UNROLL
  YCols:
    for (int c = 0; c < kPnp; ++c) {
#pragma HLS UNROLL
      y[kPnp * r + c] = w[kPnp * r] * vi[c] + w[kPnp * r + 1] * vi[kPnp + c] + w[kPnp * r + 2] * vi[2 * kPnp + c];
    }
  }
}

template <class T, int MaxPoints, int MaxObs, int Cnp = kCnp>
SbaStatus y_blocks(int nnz, const int obs_point[MaxObs], const T W[MaxObs * w_block(Cnp)],
                   const T Vinv[MaxPoints * kVBlock], T Y[MaxObs * w_block(Cnp)]) {
  if (nnz < 0 || nnz > MaxObs) return SbaStatus::kTooLarge;
YObservations:
  for (int o = 0; o < nnz; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=1
    w_times_vinv<T, Cnp>(W + w_block(Cnp) * o, Vinv + kVBlock * obs_point[o], Y + w_block(Cnp) * o);
  }
  return SbaStatus::kOk;
}

// ---------------------------------------------------------------------------------------------------
// Packed form: the Y blocks the tops synthesize (hls/tops/sba_yblocks_*).
//
// A call takes a run of observations (the camera runs of the right-hand side's calls, call_run_end over
// cam_ptr with kCameraRunCameras and kCameraRunObs) and the points they see, renumbered 0 .. np - 1 by the host:
// nothing but the pipeline is on chip, so a problem of any size is cut into calls
// (host/device/y_blocks_top.hpp). W, the point indices and Y stream in CCS order, V*^-1 is gathered:
//   obs_point    per observation, its point in the call (32 bits)
//   w            W_ij, kBlock words per observation
//   vinv         V*^-1_i, kVinv words per point of the call, gathered by observation
//   y            out: Y_ij, kBlock words per observation (padding lanes 0)
// Schedule: one pipelined loop over the call's observations at II = kII (float 8, double 16). A block's
// words in and out would allow kBlock, but per observation the step streams 2 x 64 kBlock bytes and a
// point index and gathers a V*^-1 block from DDR3, which at the model's efficiencies takes 8.7 clocks in
// float and 17.2 in double, so the loop shares each multiplier and adder as many ways as the memory leaves
// free (memory_paced_ii): a quarter of the DSP48 for no modeled time.

// Words of the packed streams for scalar T, and the loop's II.
template <class T>
struct YWords {
  static constexpr int kLanes = AxiWord512<T>::kLanes;
  static constexpr int kBlock = words_per_block(kWBlock, kLanes);  // W_ij, Y_ij: 2 (float), 4 (double)
  static constexpr int kVinv = words_per_block(kVBlock, kLanes);   // V*^-1_i: 1, 2
  static constexpr int kII = memory_paced_ii<Kc705Memory>(kBlock, Kintex7Fpu200<T>::kClockMHz, 2L * 64 * kBlock + 4,
                                                          gather_bytes<Kc705Memory>(1, 64L * kVinv));
};

// @param n            observations of this call (<= MaxObs)
// @param np           points of this call (vinv holds their blocks); every observation's point must be below it
// Returns kTooLarge (nothing written) if n or np exceeds its maximum, kBadLayout (Y undefined) if an
// observation names a point outside np (the access is clamped, never outside the arrays).
template <class T, int MaxObs, int MaxPoints>
SbaStatus y_blocks_packed(int n, int np, const int obs_point[MaxObs], const AxiWord512<T> w[MaxObs * YWords<T>::kBlock],
                          const AxiWord512<T> vinv[MaxPoints * YWords<T>::kVinv],
                          AxiWord512<T> y[MaxObs * YWords<T>::kBlock]) {
  typedef YWords<T> Wd;
  constexpr int kII = Wd::kII;  // pragma argument: a plain constexpr name (UG1399)
  (void)kII;
  if (n < 0 || n > MaxObs || np < 0 || np > MaxPoints) return SbaStatus::kTooLarge;
  bool bad = false;
YPackedObs:
  for (int o = 0; o < n; ++o) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxObs
#pragma HLS PIPELINE II=kII
    const int i = obs_point[o];
    const bool ok = i >= 0 && i < np;
    bad = bad || !ok;
    T wb[kWBlock], vi[kVBlock], yb[kWBlock];
#pragma HLS ARRAY_PARTITION variable=wb complete
#pragma HLS ARRAY_PARTITION variable=vi complete
#pragma HLS ARRAY_PARTITION variable=yb complete
    unpack_words<T, kWBlock, Wd::kBlock>(w + static_cast<long>(Wd::kBlock) * o, wb);
    unpack_words<T, kVBlock, Wd::kVinv>(vinv + static_cast<long>(Wd::kVinv) * (ok ? i : 0), vi);
    w_times_vinv(wb, vi, yb);
    pack_words<T, kWBlock, Wd::kBlock>(yb, y + static_cast<long>(Wd::kBlock) * o);
  }
  return bad ? SbaStatus::kBadLayout : SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
