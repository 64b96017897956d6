#include "host/ba/reduced_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/CholmodSupport>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/s_solve.hpp"
#include "host/ba/parallel_schur.hpp"
#include "host/ba/sba_kernels.hpp"
#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"

namespace lmhls::ba {

SolverKind parse_solver(const std::string& name) {
  if (name == "dense") return SolverKind::kDense;
  if (name == "sparse") return SolverKind::kSparse;
  if (name == "auto") return SolverKind::kAuto;
  if (name == "kernel") return SolverKind::kKernel;
  if (name == "pcg") return SolverKind::kPcg;
  fail(ExitCode::kUsage,
       "--solver: unknown solver '" + printable(name) + "' (expected dense, sparse, auto, kernel or pcg)");
}

namespace {
// The auto rule. Dense while S is at least half full and m <= 1000 (Ladybug: 84 % full, dense wins);
// otherwise CHOLMOD while S is small enough that its factor stays cheap, PCG beyond. The PCG threshold is
// the number of S tiles (pairs), which both the factor's fill and CHOLMOD's time grow with.
struct AutoChoice {
  SolverKind kind;
  std::string why;
};
constexpr long kAutoPcgPairs = 20000;
AutoChoice auto_choice(const Visibility& vis) {
  const double tiles = 0.5 * vis.m * (vis.m + 1.0);
  const double density = vis.num_pairs() / tiles;
  char buf[256];
  if (vis.m <= 1000 && density >= 0.5) {
    std::snprintf(buf, sizeof buf, "dense: %d cameras <= 1000 and S %.0f%% full (>= 50%%)", vis.m, 100 * density);
    return {SolverKind::kDense, buf};
  }
  if (vis.num_pairs() <= kAutoPcgPairs) {
    std::snprintf(buf, sizeof buf, "sparse: S %.1f%% full, %d tiles <= %ld", 100 * density, vis.num_pairs(),
                  kAutoPcgPairs);
    return {SolverKind::kSparse, buf};
  }
  std::snprintf(buf, sizeof buf, "pcg: S %.1f%% full, %d tiles > %ld (factorisation too costly)", 100 * density,
                vis.num_pairs(), kAutoPcgPairs);
  return {SolverKind::kPcg, buf};
}
}  // namespace

SolverKind resolve_solver(SolverKind kind, const Visibility& vis) {
  return kind != SolverKind::kAuto ? kind : auto_choice(vis).kind;
}

std::string solver_reason(SolverKind kind, const Visibility& vis) {
  return kind != SolverKind::kAuto ? "requested" : "auto: " + auto_choice(vis).why;
}

const char* solver_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::kDense: return "dense";
    case SolverKind::kSparse: return "sparse";
    case SolverKind::kKernel: return "kernel";
    case SolverKind::kPcg: return "pcg";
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
  PcgSettings pcg;
  int iterations = 0;
  // dense
  Matrix dense;
  Vector rhs;
  // sparse (CHOLMOD works in double)
  Eigen::SparseMatrix<double> sparse;
  std::vector<int> value_index;  // per pair tile entry (81 per pair): index into sparse.valuePtr() or -1
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper> cholmod;
  Eigen::VectorXd rhs_d;
  // pcg
  std::vector<T> minv, work;
  std::unique_ptr<ParallelTileProduct<T>> parallel_product;  // when the pool has more than one thread

  // kernel
  static constexpr int kKernelMaxDim = 9 * 1024;
  std::vector<T> rowmajor, kernel_rhs;

  Impl(SolverKind k, const Visibility& v, const PcgSettings& ps, WorkerPool* pool)
      : kind(k), vis(v), dim(9 * v.m), pcg(ps) {
    rhs.resize(dim);
    if (kind == SolverKind::kPcg) {
      if (ps.max_iterations < 1 || ps.max_iterations > kPcgMaxIterations)
        fail(ExitCode::kUsage, "--pcg-max-iterations: expected 1.." + std::to_string(kPcgMaxIterations) +
                                   ", got " + std::to_string(ps.max_iterations));
      if (!(ps.tolerance > 0 && ps.tolerance < 1))
        fail(ExitCode::kUsage, "--pcg-tolerance: expected a value in (0, 1), got " + std::to_string(ps.tolerance));
      minv.resize(static_cast<std::size_t>(81) * v.m);
      work.resize(static_cast<std::size_t>(3) * dim);
      if (pool) parallel_product = std::make_unique<ParallelTileProduct<T>>(v, *pool);
      return;
    }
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
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(static_cast<std::size_t>(pairs) * 81);
    for (int p = 0; p < pairs; ++p) {
      const int j = v.pair_cam[2 * p], kk = v.pair_cam[2 * p + 1];
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 9; ++c)
          if (j != kk || r <= c) trip.emplace_back(9 * j + r, 9 * kk + c, 1.0);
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
    trip.clear();
    trip.shrink_to_fit();
    rhs_d.resize(dim);
    // CHOLMOD prints its warnings ("matrix not positive definite") to stderr by default; a rejected
    // factorisation is an expected event of LM (a step is rejected, the damping grows), reported through
    // info(), so nothing is printed into the user's log.
    cholmod.cholmod().print = 0;
    cholmod.analyzePattern(sparse);
  }

  bool solve(const T* tiles, const T* e, T* delta_a) {
    const int pairs = vis.num_pairs();
    for (int i = 0; i < dim; ++i) rhs[i] = e[i];
    iterations = 0;
    if (kind == SolverKind::kPcg) {
      sba::PcgReport<T> rep{};
      sba::SbaStatus st;
      if (parallel_product) {
        parallel_product->set_tiles(tiles);
        st = sba::pcg_solve_with<T, HostMaxima::kCameras, HostMaxima::kPairs, kPcgMaxIterations, ParallelTileProduct<T>>(
            vis.m, pairs, vis.diag_pair.data(), tiles, *parallel_product, e, T(pcg.tolerance), pcg.max_iterations,
            rhs.data(), minv.data(), work.data(), &rep, T(pcg.model_tolerance));
      } else {
        st = sba::pcg_solve<T, HostMaxima::kCameras, HostMaxima::kPairs, kPcgMaxIterations>(
            vis.m, pairs, vis.pair_cam.data(), vis.diag_pair.data(), tiles, e, T(pcg.tolerance), pcg.max_iterations,
            rhs.data(), minv.data(), work.data(), &rep, T(pcg.model_tolerance));
      }
      iterations = rep.iterations;
      if (st != sba::SbaStatus::kOk) return false;
    } else if (kind == SolverKind::kKernel) {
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
      double* values = sparse.valuePtr();
      const std::size_t entries = static_cast<std::size_t>(pairs) * 81;
      for (std::size_t q = 0; q < entries; ++q)
        if (value_index[q] >= 0) values[value_index[q]] = double(tiles[q]);
      cholmod.factorize(sparse);  // a non-positive pivot (S not SPD) sets info() to NumericalIssue
      if (cholmod.info() != Eigen::Success) return false;
      for (int i = 0; i < dim; ++i) rhs_d[i] = double(e[i]);
      rhs_d = cholmod.solve(rhs_d);
      if (cholmod.info() != Eigen::Success) return false;
      for (int i = 0; i < dim; ++i) rhs[i] = T(rhs_d[i]);
    }
    for (int i = 0; i < dim; ++i) {
      if (!std::isfinite(static_cast<double>(rhs[i]))) return false;
      delta_a[i] = rhs[i];
    }
    return true;
  }
};

template <class T>
ReducedSolver<T>::ReducedSolver(SolverKind kind, const Visibility& vis, const PcgSettings& pcg, WorkerPool* pool)
    : impl_(new Impl(resolve_solver(kind, vis), vis, pcg, pool)) {}
template <class T>
ReducedSolver<T>::~ReducedSolver() = default;
template <class T>
bool ReducedSolver<T>::solve(const T* tiles, const T* e, T* delta_a) {
  return impl_->solve(tiles, e, delta_a);
}

template <class T>
int ReducedSolver<T>::last_iterations() const {
  return impl_->iterations;
}

template class ReducedSolver<float>;
template class ReducedSolver<double>;

}  // namespace lmhls::ba
