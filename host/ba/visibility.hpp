// The visibility structure of a BAL problem in the layout of hls/sba/sba_layout.hpp, built once per problem
// (the sparsity never changes between LM iterations): CCS by camera, its transpose by point, and the
// camera-pair list with each pair's common points for the S-tile engine.
#pragma once

#include <vector>

#include "host/ba/bal_problem.hpp"

namespace lmhls::ba {

struct Visibility {
  int m = 0, n = 0, nnz = 0;
  std::vector<int> cam_ptr;     // m + 1
  std::vector<int> obs_point;   // nnz, CCS order (by camera, then point)
  std::vector<int> obs_camera;  // nnz
  std::vector<int> file_obs;    // nnz: CCS observation o is observation file_obs[o] of the BAL file
  std::vector<int> point_ptr;   // n + 1
  std::vector<int> point_obs;   // nnz: observations of each point, ascending camera
  // Camera pairs (j <= k) sharing at least one point, ordered by j then k; diagonal pairs always present.
  std::vector<int> pair_cam;   // 2 per pair
  std::vector<int> pair_ptr;   // pairs + 1
  std::vector<int> term_y;     // per term: observation (i, j)
  std::vector<int> term_w;     // per term: observation (i, k)
  std::vector<int> diag_pair;  // m: index of pair (j, j)
  int num_pairs() const { return static_cast<int>(pair_cam.size() / 2); }
  int num_terms() const { return static_cast<int>(term_y.size()); }
};

Visibility build_visibility(const BalProblem& problem);

}  // namespace lmhls::ba
