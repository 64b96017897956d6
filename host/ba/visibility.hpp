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
  std::vector<int> point_cam;   // nnz: the camera of each of those, obs_camera[point_obs[k]]
  // Camera pairs (j <= k) sharing at least one point, ordered by j then k; diagonal pairs always present.
  std::vector<int> pair_cam;   // 2 per pair
  std::vector<int> pair_ptr;   // pairs + 1: pair p's terms are pair_ptr[p] .. pair_ptr[p + 1] - 1
  std::vector<int> term_y;     // per term: observation (i, j)  (empty when built with TermLists::kCountOnly)
  std::vector<int> term_w;     // per term: observation (i, k)
  std::vector<int> diag_pair;  // m: index of pair (j, j)
  // PointOrder::kByFirstCamera: the file's index of point i (obs_point, point_ptr and every per-point array
  // of the adjuster count points this way); empty for PointOrder::kFile, where point i is the file's.
  std::vector<int> point_file;
  int num_pairs() const { return static_cast<int>(pair_cam.size() / 2); }
  int num_terms() const { return pair_ptr.empty() ? 0 : pair_ptr.back(); }
};

// kBuild: the term lists the S-tile engine reads. kCountOnly: pairs and their term counts (pair_ptr) only,
// for a solve that never forms S (the matrix-free PCG): the lists are the largest part of the structure
// (two words per term; 11 M terms for 1 M observations of a 3000-camera photo collection).
enum class TermLists { kBuild, kCountOnly };

// How the structure numbers the points. kFile: as the file does. kByFirstCamera: by each point's lowest
// camera, ties in file order (points no camera sees last). A point's observations read and write its
// cameras' 9-vectors (the CG product's gathers of p and sums into S p, the Jacobian's camera blocks); in
// this order consecutive points share their first camera and mostly the rest, so those vectors stay in
// cache from one point to the next, where a file's order (BAL files list points by track) carries no such
// locality: a product over a 5000-camera photo collection takes 55 ms instead of 72 (one thread).
enum class PointOrder { kFile, kByFirstCamera };

Visibility build_visibility(const BalProblem& problem, TermLists terms = TermLists::kBuild,
                            PointOrder order = PointOrder::kFile);
// Adds the term lists to a structure built with kCountOnly (nothing to do when they are there).
void list_terms(Visibility& v);

}  // namespace lmhls::ba
