#include "host/ba/reduced_solver.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "hls/sba/s_solve.hpp"
#include "host/common/errors.hpp"

namespace lmhls::ba {

SolverKind parse_solver(const std::string& name) {
  if (name == "dense") return SolverKind::kDense;
  if (name == "sparse") return SolverKind::kSparse;
  if (name == "auto") return SolverKind::kAuto;
  if (name == "kernel") return SolverKind::kKernel;
  fail(ExitCode::kUsage, "--solver: unknown solver '" + name + "' (expected dense, sparse, auto or kernel)");
}

SolverKind resolve_solver(SolverKind kind, const Visibility& vis) {
  if (kind != SolverKind::kAuto) return kind;
  const double tiles = 0.5 * vis.m * (vis.m + 1.0);
  return (vis.m <= 1000 && vis.num_pairs() >= 0.5 * tiles) ? SolverKind::kDense : SolverKind::kSparse;
}

const char* solver_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::kDense: return "dense";
    case SolverKind::kSparse: return "sparse";
    case SolverKind::kKernel: return "kernel";
    default: return "auto";
  }
}

template <class T>
struct ReducedSolver<T>::Impl {
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  SolverKind kind;
  const Visibility& vis;
  int dim;
  // dense
  Matrix dense;
  Vector rhs;
  // sparse
  Eigen::SparseMatrix<T> sparse;
  std::vector<int> value_index;  // per pair tile entry (81 per pair): index into sparse.valuePtr() or -1
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<T>, Eigen::Upper> ldlt;

  // kernel
  static constexpr int kKernelMaxDim = 9 * 1024;
  std::vector<T> rowmajor, kernel_rhs;

  Impl(SolverKind k, const Visibility& v) : kind(k), vis(v), dim(9 * v.m) {
    rhs.resize(dim);
    if (kind == SolverKind::kKernel) {
      if (dim > kKernelMaxDim)
        fail(ExitCode::kUsage, "--solver kernel: at most 1024 cameras (the kernel's maximum), got " +
                                   std::to_string(v.m));
      rowmajor.assign(static_cast<std::size_t>(dim) * dim, T(0));
      kernel_rhs.resize(dim);
      return;
    }
    if (kind == SolverKind::kDense) {
      dense.setZero(dim, dim);
      return;
    }
    const int pairs = v.num_pairs();
    std::vector<Eigen::Triplet<T>> trip;
    trip.reserve(static_cast<std::size_t>(pairs) * 81);
    for (int p = 0; p < pairs; ++p) {
      const int j = v.pair_cam[2 * p], kk = v.pair_cam[2 * p + 1];
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 9; ++c)
          if (j != kk || r <= c) trip.emplace_back(9 * j + r, 9 * kk + c, T(1));
    }
    sparse.resize(dim, dim);
    sparse.setFromTriplets(trip.begin(), trip.end());
    sparse.makeCompressed();
    value_index.assign(static_cast<std::size_t>(pairs) * 81, -1);
    for (int p = 0; p < pairs; ++p) {
      const int j = v.pair_cam[2 * p], kk = v.pair_cam[2 * p + 1];
      for (int c = 0; c < 9; ++c) {
        const int col = 9 * kk + c;
        const int* rows = sparse.innerIndexPtr();
        const int begin = sparse.outerIndexPtr()[col], end = sparse.outerIndexPtr()[col + 1];
        for (int r = 0; r < 9; ++r) {
          if (j == kk && r > c) continue;
          const int row = 9 * j + r;
          const int* at = std::lower_bound(rows + begin, rows + end, row);
          value_index[81 * p + 9 * r + c] = static_cast<int>(at - rows);
        }
      }
    }
    ldlt.analyzePattern(sparse);
  }

  bool solve(const T* tiles, const T* e, T* delta_a) {
    const int pairs = vis.num_pairs();
    for (int i = 0; i < dim; ++i) rhs[i] = e[i];
    if (kind == SolverKind::kKernel) {
      std::fill(rowmajor.begin(), rowmajor.end(), T(0));
      for (int p = 0; p < pairs; ++p) {
        const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
        for (int r = 0; r < 9; ++r)
          for (int c = 0; c < 9; ++c)
            rowmajor[static_cast<std::size_t>(9 * j + r) * dim + 9 * k + c] = tiles[81 * p + 9 * r + c];
      }
      for (int i = 0; i < dim; ++i) kernel_rhs[i] = e[i];
      if (sba::s_solve<T, kKernelMaxDim>(dim, rowmajor.data(), kernel_rhs.data()) != sba::SbaStatus::kOk)
        return false;
      for (int i = 0; i < dim; ++i) rhs[i] = kernel_rhs[i];
    } else if (kind == SolverKind::kDense) {
      // The previous factorisation overwrote the upper triangle, fill-in included: clear it.
      dense.template triangularView<Eigen::Upper>().setZero();
      for (int p = 0; p < pairs; ++p) {
        const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
        const T* t = tiles + 81 * p;
        for (int c = 0; c < 9; ++c)
          for (int r = 0; r < 9; ++r) dense(9 * j + r, 9 * k + c) = t[9 * r + c];
      }
      Eigen::LLT<Eigen::Ref<Matrix>, Eigen::Upper> llt(dense);
      if (llt.info() != Eigen::Success) return false;
      llt.solveInPlace(rhs);
    } else {
      T* values = sparse.valuePtr();
      const std::size_t entries = static_cast<std::size_t>(pairs) * 81;
      for (std::size_t q = 0; q < entries; ++q)
        if (value_index[q] >= 0) values[value_index[q]] = tiles[q];
      ldlt.factorize(sparse);
      if (ldlt.info() != Eigen::Success) return false;
      const Eigen::Matrix<T, Eigen::Dynamic, 1>& d = ldlt.vectorD();
      for (int i = 0; i < dim; ++i)
        if (!(d[i] > T(0))) return false;
      rhs = ldlt.solve(rhs);
    }
    for (int i = 0; i < dim; ++i) {
      if (!std::isfinite(static_cast<double>(rhs[i]))) return false;
      delta_a[i] = rhs[i];
    }
    return true;
  }
};

template <class T>
ReducedSolver<T>::ReducedSolver(SolverKind kind, const Visibility& vis)
    : impl_(new Impl(resolve_solver(kind, vis), vis)) {}
template <class T>
ReducedSolver<T>::~ReducedSolver() = default;
template <class T>
bool ReducedSolver<T>::solve(const T* tiles, const T* e, T* delta_a) {
  return impl_->solve(tiles, e, delta_a);
}

template class ReducedSolver<float>;
template class ReducedSolver<double>;

}  // namespace lmhls::ba
