#include "host/ba/free_parameter_solver.hpp"

#include <cmath>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

namespace lmhls::ba {

template <class T>
struct FreeParameterSolver<T>::Impl {
  const Visibility& vis;
  const FreeParameters& free;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> M;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  Eigen::VectorXd rhs, x;
  std::vector<double> dtheta;
  bool analysed = false;

  Impl(const Visibility& v, const FreeParameters& f) : vis(v), free(f), M(f.count, f.count), rhs(f.count) {}

  // The lower triangle of P^T S P from the upper-triangle tiles (header: assembly).
  void assemble(const T* tiles) {
    triplets.clear();
    const auto add = [&](int q1, int q2, double v) {
      if (q1 < 0 || q2 < 0) return;
      if (q1 >= q2) triplets.emplace_back(q1, q2, v);
    };
    for (int p = 0; p < vis.num_pairs(); ++p) {
      const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
      const T* tile = tiles + 81 * static_cast<std::size_t>(p);
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 9; ++c) {
          const int a = free.index[9 * j + r], b = free.index[9 * k + c];
          const double v = double(tile[9 * r + c]);
          add(a, b, v);
          if (j != k) add(b, a, v);
        }
    }
    M.setFromTriplets(triplets.begin(), triplets.end());
  }
};

template <class T>
FreeParameterSolver<T>::FreeParameterSolver(const Visibility& vis, const FreeParameters& free)
    : impl_(std::make_unique<Impl>(vis, free)) {}

template <class T>
FreeParameterSolver<T>::~FreeParameterSolver() = default;

template <class T>
const std::vector<double>& FreeParameterSolver<T>::delta_theta() const {
  return impl_->dtheta;
}

template <class T>
bool FreeParameterSolver<T>::solve(const T* tiles, const T* e, T* delta_a) {
  Impl& s = *impl_;
  const std::vector<int>& index = s.free.index;
  s.assemble(tiles);
  if (!s.analysed) {
    s.llt.analyzePattern(s.M);
    s.analysed = true;
  }
  s.llt.factorize(s.M);
  if (s.llt.info() != Eigen::Success) return false;
  s.rhs.setZero();
  for (std::size_t r = 0; r < index.size(); ++r)
    if (index[r] >= 0) s.rhs[index[r]] += double(e[r]);
  s.x = s.llt.solve(s.rhs);
  if (s.llt.info() != Eigen::Success || !s.x.allFinite()) return false;
  s.dtheta.assign(s.x.data(), s.x.data() + s.x.size());
  for (std::size_t r = 0; r < index.size(); ++r) delta_a[r] = index[r] >= 0 ? T(s.x[index[r]]) : T(0);
  return true;
}

template class FreeParameterSolver<float>;
template class FreeParameterSolver<double>;

}  // namespace lmhls::ba
