// The two steps around the reduced camera matrix S, split between threads with the same results as one
// thread: forming the S tiles (Algorithm 1, line 10) and the PCG product q = S p.
//
// Tiles. S_jk depends only on pair (j, k)'s terms, so the pair list is cut into runs of consecutive
// pairs, each run a call of the flat S-tile engine on its own slice of S; every tile is the engine's own.
// Product. q = S p is a sum over tiles. The tile list is cut into runs of consecutive tiles; each run adds
// its tiles' terms, in tile order, into a partial q of its own with tile_product itself (so within a run the
// arithmetic is the kernel's), and q is the sum of the runs' partial q in run order. A run reads each tile
// once, so the threads share the memory traffic instead of repeating it. The sums are grouped by run, so
// they are rounded differently from one tile_product over all tiles (the CG iterates agree to rounding);
// the grouping depends on the data only.
// Matrix-free product. q = U* p - W (V*^-1 (W^T p)) is three passes (pcg_solve.hpp): u_o for every
// observation, t_i for every point, then q_j for every camera. Each u_o, t_i and q_j is one owner's value
// in the kernel's own order, so the observations, the points (at multiples of the lane count, the kernel's
// point groups) and the cameras are cut into runs, and every run is the kernel's pass on its range: the
// result is the bits of one matrix_free_product call, for any number of runs. The Schur-Jacobi blocks of the matrix-free solve are
// per camera as well and are cut the same way.
// The runs are cut by the data (terms, tiles, cameras and observations), never by the thread count, so any
// --threads gives the same bits.
#pragma once

#include <vector>

#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {

// S tiles of every pair (81 words per pair, pair order) from U*, Y and W, in runs of consecutive pairs
// spread over `pool`. Returns false if the engine refused a size.
template <class T>
bool parallel_s_tiles(const Visibility& vis, WorkerPool& pool, const T* ustar, const T* y, const T* w, T* s);

// q = S p from the tiles in runs (above), spread over `pool` (the Op of sba::pcg_solve_with).
template <class T>
class ParallelTileProduct {
 public:
  ParallelTileProduct(const Visibility& vis, WorkerPool& pool);
  void set_tiles(const T* tiles) { tiles_ = tiles; }
  void operator()(const T* p, T* q) const;

 private:
  WorkerPool* pool_;
  const T* tiles_ = nullptr;
  std::vector<int> run_begin_;      // run r holds tiles run_begin_[r] .. run_begin_[r + 1] - 1
  std::vector<int> local_cam_;      // per tile, its (j, k) counted from its run's first camera
  std::vector<int> run_cam_begin_;  // cameras [run_cam_begin_[r], run_cam_end_[r]) are all its tiles touch
  std::vector<int> run_cam_end_;
  mutable std::vector<T> partial_;  // per run, 9 words per camera of its range
  std::vector<long> partial_at_;    // per run, offset of its partial q in partial_
  std::vector<int> sum_begin_;      // the final sum: task u adds up cameras sum_begin_[u] .. sum_begin_[u + 1] - 1
};

// q = U* p - W (V*^-1 (W^T p)) in runs of points and of cameras spread over `pool` (the Op of
// sba::pcg_iterate), and the matrix-free Schur-Jacobi blocks in runs of cameras.
template <class T>
class ParallelMatrixFreeProduct {
 public:
  ParallelMatrixFreeProduct(const Visibility& vis, WorkerPool& pool);
  // The blocks of this LM step: U*, W, V*^-1 (read by every product until the next call).
  void set_blocks(const T* ustar, const T* w, const T* vinv);
  // Minv_j = (U*_j - sum Y W^T)^-1 for every camera (sba::schur_jacobi_matrix_free); false if a block is
  // not positive definite.
  bool schur_jacobi(const T* y, T* minv) const;
  void operator()(const T* p, T* q) const;

 private:
  const Visibility* vis_;
  WorkerPool* pool_;
  const T *ustar_ = nullptr, *w_ = nullptr, *vinv_ = nullptr;
  std::vector<int> obs_begin_;     // run r holds observations obs_begin_[r] .. obs_begin_[r + 1] - 1,
  std::vector<int> point_begin_;   // points point_begin_[r] .. point_begin_[r + 1] - 1
  std::vector<int> camera_begin_;  // or cameras camera_begin_[r] .. camera_begin_[r + 1] - 1
  mutable std::vector<T> u_;       // 3 words per observation: W^T p
  mutable std::vector<T> t_;       // 3 words per point: V*^-1 W^T p
};

}  // namespace lmhls::ba
