#include "host/ba/visibility.hpp"

#include <algorithm>

namespace lmhls::ba {

namespace {

// Pairs and terms. (Re)builds pair_cam, pair_ptr, diag_pair and, with `lists`, term_y and term_w.
void pairs_and_terms(Visibility& v, bool lists) {
  v.pair_cam.clear();
  v.pair_ptr.clear();
  v.term_y.clear();
  v.term_w.clear();
  // For camera j, every observation o = (i, j) pairs with every observation o' = (i, k)
  // of the same point with k >= j (for k == j that includes o' == o and, with repeated observations,
  // both orders), giving S_jk's term Y_o W_o'^T. Terms of row j are grouped by k with a counting sort
  // over the cameras touched by row j.
  const int m = v.m;
  std::vector<int> count(m, 0), slot(m, 0), touched;
  std::vector<int> row_y, row_w, row_k;
  v.diag_pair.assign(m, -1);
  v.pair_ptr.push_back(0);
  for (int j = 0; j < m; ++j) {
    touched.clear();
    row_y.clear();
    row_w.clear();
    row_k.clear();
    for (int o = v.cam_ptr[j]; o < v.cam_ptr[j + 1]; ++o) {
      const int i = v.obs_point[o];
      for (int t = v.point_ptr[i]; t < v.point_ptr[i + 1]; ++t) {
        const int o2 = v.point_obs[t];
        const int k = v.obs_camera[o2];
        if (k < j) continue;
        if (count[k]++ == 0) touched.push_back(k);
        if (!lists) continue;
        row_y.push_back(o);
        row_w.push_back(o2);
        row_k.push_back(k);
      }
    }
    std::sort(touched.begin(), touched.end());
    int offset = v.pair_ptr.back();
    for (int k : touched) {
      slot[k] = offset;
      offset += count[k];
      if (k == j) v.diag_pair[j] = v.num_pairs();
      v.pair_cam.push_back(j);
      v.pair_cam.push_back(k);
      v.pair_ptr.push_back(offset);
    }
    if (lists) {
      v.term_y.resize(offset);
      v.term_w.resize(offset);
    }
    for (std::size_t t = 0; t < row_y.size(); ++t) {
      const int s = slot[row_k[t]]++;
      v.term_y[s] = row_y[t];
      v.term_w[s] = row_w[t];
    }
    for (int k : touched) count[k] = 0;
  }
}

}  // namespace

Visibility build_visibility(const BalProblem& p, TermLists terms, PointOrder order) {
  Visibility v;
  v.m = p.num_cameras;
  v.n = p.num_points;
  v.nnz = p.num_observations;
  const int m = v.m, n = v.n, nnz = v.nnz;
  // point_of[f]: the structure's index of file point f (order's numbering).
  std::vector<int> point_of;
  if (order == PointOrder::kByFirstCamera) {
    std::vector<int> first(n, m);
    for (int o = 0; o < nnz; ++o) first[p.obs_point[o]] = std::min(first[p.obs_point[o]], p.obs_camera[o]);
    std::vector<int> count(m + 2, 0);
    for (int f = 0; f < n; ++f) ++count[first[f] + 1];
    for (int j = 0; j <= m; ++j) count[j + 1] += count[j];
    v.point_file.resize(n);
    point_of.resize(n);
    for (int f = 0; f < n; ++f) {
      const int i = count[first[f]]++;
      v.point_file[i] = f;
      point_of[f] = i;
    }
  }
  const auto point = [&](int o) { return point_of.empty() ? p.obs_point[o] : point_of[p.obs_point[o]]; };

  // CCS: counting sort of the observations by camera, then by point inside a camera (stable by point
  // first, via a counting sort on points).
  std::vector<int> by_point(nnz);
  {
    std::vector<int> count(n + 1, 0);
    for (int o = 0; o < nnz; ++o) ++count[point(o) + 1];
    for (int i = 0; i < n; ++i) count[i + 1] += count[i];
    for (int o = 0; o < nnz; ++o) by_point[count[point(o)]++] = o;
  }
  v.cam_ptr.assign(m + 1, 0);
  for (int o = 0; o < nnz; ++o) ++v.cam_ptr[p.obs_camera[o] + 1];
  for (int j = 0; j < m; ++j) v.cam_ptr[j + 1] += v.cam_ptr[j];
  v.file_obs.resize(nnz);
  v.obs_point.resize(nnz);
  v.obs_camera.resize(nnz);
  {
    std::vector<int> next(v.cam_ptr.begin(), v.cam_ptr.end() - 1);
    for (int f : by_point) {
      const int o = next[p.obs_camera[f]]++;
      v.file_obs[o] = f;
      v.obs_point[o] = point(f);
      v.obs_camera[o] = p.obs_camera[f];
    }
  }
  // Transpose: observations per point in ascending CCS index, hence ascending camera.
  v.point_ptr.assign(n + 1, 0);
  for (int o = 0; o < nnz; ++o) ++v.point_ptr[v.obs_point[o] + 1];
  for (int i = 0; i < n; ++i) v.point_ptr[i + 1] += v.point_ptr[i];
  v.point_obs.resize(nnz);
  {
    std::vector<int> next(v.point_ptr.begin(), v.point_ptr.end() - 1);
    for (int o = 0; o < nnz; ++o) v.point_obs[next[v.obs_point[o]]++] = o;
  }
  v.point_cam.resize(nnz);
  for (int k = 0; k < nnz; ++k) v.point_cam[k] = v.obs_camera[v.point_obs[k]];

  pairs_and_terms(v, terms == TermLists::kBuild);
  return v;
}

void list_terms(Visibility& v) {
  if (v.term_y.empty() && v.num_terms() > 0) pairs_and_terms(v, true);
}

}  // namespace lmhls::ba
