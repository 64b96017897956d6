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
// Matrix-free product. q = U* p - W (V*^-1 (W^T p)) is a pass over the points with A and B in point order
// (matrix_free_product.hpp: each point's t_i, then its blocks' -A^T (B t_i) added into per-camera sums) and
// a pass over the cameras (q_j = U*_j p_j + the sums). The points are cut into at most kMatrixFreeRuns runs,
// each adding into a partial sum of its own over all cameras with the kernel's point pass; a camera's sum is
// the runs' partial sums in run order, and the cameras are cut into runs for the kernel's camera pass. With
// one run this is one matrix_free_product call bit for bit. A and B are put in point order once per solve,
// in runs of positions, into storage the caller lends (24 words per observation). The Schur-Jacobi blocks
// are per camera and cut by cameras.
// The runs are cut by the data (terms, tiles, cameras and observations), never by the thread count, so any
// --threads gives the same bits.
#pragma once

#include <vector>

#include "hls/sba/sba_layout.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/worker_pool.hpp"

namespace lmhls::ba {

// C: the camera parameters (the width of a camera block; sba::kCnp = 9 for BAL cameras).
// S tiles of every pair (C^2 words per pair, pair order) from U*, Y and W, in runs of consecutive pairs
// spread over `pool`. Returns false if the engine refused a size.
template <class T, int C = sba::kCnp>
bool parallel_s_tiles(const Visibility& vis, WorkerPool& pool, const T* ustar, const T* y, const T* w, T* s);

// q = S p from the tiles in runs (above), spread over `pool` (the Op of sba::pcg_solve_with).
template <class T, int C = sba::kCnp>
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
  mutable std::vector<T> partial_;  // per run, C words per camera of its range
  std::vector<long> partial_at_;    // per run, offset of its partial q in partial_
  std::vector<int> sum_begin_;      // the final sum: task u adds up cameras sum_begin_[u] .. sum_begin_[u + 1] - 1
};

// q = U* p - W (V*^-1 (W^T p)) in runs of points and of cameras spread over `pool` (the Op of
// sba::pcg_iterate), after prepare().
template <class T, int C = sba::kCnp>
class ParallelMatrixFreeProduct {
 public:
  ParallelMatrixFreeProduct(const Visibility& vis, WorkerPool& pool);
  // Once per solve: Minv_j = (U*_j - sum A^T B V*^-1 B^T A)^-1 for every camera (sba::schur_jacobi_matrix_free)
  // from A and B in camera order; the products read abp, the same blocks in point order
  // (ParallelSteps::point_order), until the next prepare. False if a block is not positive definite.
  // invert = false leaves the blocks themselves, D_j = U*_j - sum A^T B V*^-1 B^T A, in minv (sba::schur_diagonal_blocks),
  // for a preconditioner assembled from them (the solve over free parameters, reduced_solver.cpp).
  bool prepare(const T* ustar, const T* A, const T* B, const T* vinv, T* minv, const T* abp, bool invert = true);
  void operator()(const T* p, T* q) const;
  int runs() const { return static_cast<int>(point_begin_.size()) - 1; }

 private:
  const Visibility* vis_;
  WorkerPool* pool_;
  const T *ustar_ = nullptr, *abp_ = nullptr, *vinv_ = nullptr;
  std::vector<int> point_begin_;   // the point pass: points point_begin_[r] .. point_begin_[r + 1] - 1
  std::vector<int> camera_begin_;  // cameras camera_begin_[r] .. camera_begin_[r + 1] - 1
  mutable std::vector<T> partial_;  // per point run, C words per camera
  mutable std::vector<T> acc_;      // C per camera: the runs' partial sums added
};

}  // namespace lmhls::ba
