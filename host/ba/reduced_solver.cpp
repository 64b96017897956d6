#include "host/ba/reduced_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/CholmodSupport>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "hls/sba/opencv_camera.hpp"
#include "hls/sba/pcg_solve.hpp"
#include "hls/sba/s_solve.hpp"
#include "host/ba/auto_solver.hpp"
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
  if (name == "matrix-free") return SolverKind::kMatrixFree;
  fail(ExitCode::kUsage, "--solver: unknown solver '" + printable(name) +
                             "' (expected dense, sparse, auto, kernel, pcg or matrix-free)");
}

SolverKind resolve_solver(SolverKind kind, const Visibility& vis, bool tiles_required) {
  return kind != SolverKind::kAuto ? kind : auto_choice(vis, tiles_required).kind;
}

std::string solver_reason(SolverKind kind, const Visibility& vis, bool tiles_required) {
  return kind != SolverKind::kAuto ? "requested" : "auto: " + auto_choice(vis, tiles_required).why;
}

const char* solver_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::kDense: return "dense";
    case SolverKind::kSparse: return "sparse";
    case SolverKind::kKernel: return "kernel";
    case SolverKind::kPcg: return "pcg";
    case SolverKind::kMatrixFree: return "matrix-free";
    default: return "auto";
  }
}

bool solver_uses_tiles(SolverKind kind) { return kind != SolverKind::kMatrixFree; }

template <class T, int C>
struct ReducedSolver<T, C>::Impl {
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  static constexpr int kTile = C * C;  // words of a C x C tile
  SolverKind kind;
  const Visibility& vis;
  const FreeParameters* free;  // null: the per-image vectors; else the sparse solve is over these (header)
  int dim;
  PcgSettings pcg;
  int iterations = 0;
  bool converged = false;  // of the last CG solve
  // dense
  Matrix dense;
  Vector rhs;
  // sparse (CHOLMOD works in double)
  Eigen::SparseMatrix<double> sparse;
  // Where each tile entry goes in sparse.valuePtr(): the first entry of a value is assigned (kTile per pair,
  // -1 none), the others that fall on it (shared free parameters) are added after.
  std::vector<int> value_index;
  std::vector<std::pair<int, int>> value_added;  // (tile entry, value)
  std::vector<double> free_step;                 // d_theta of the last solve over free parameters
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper> cholmod;
  Eigen::VectorXd rhs_d;
  // pcg
  std::vector<T> minv, work;
  std::unique_ptr<ParallelTileProduct<T, C>> parallel_product;  // when the pool has more than one thread
  // matrix-free (with its own one-thread pool when none is given: the same runs, the same bits)
  std::unique_ptr<WorkerPool> own_pool;
  std::unique_ptr<ParallelMatrixFreeProduct<T, C>> matrix_free;
  // matrix-free over free parameters (header): theta in the padded blocks of free_blocks
  FreeBlocks blocks;
  std::vector<T> schur_blocks;                 // D_j, kTile per image
  std::vector<T> pad_e, pad_x, pad_minv;       // P^T e, d_theta, the groups' inverted blocks (padded layout)
  mutable std::vector<T> full_p, full_q;       // P p and S P p, C per image

  // kernel
  static constexpr int kKernelMaxDim = C * 1024;
  std::vector<T> rowmajor, kernel_rhs;

  Impl(SolverKind k, const Visibility& v, const PcgSettings& ps, WorkerPool* pool, const FreeParameters* f)
      : kind(f && k != SolverKind::kMatrixFree ? SolverKind::kSparse : k), vis(v), free(f),
        dim(f ? f->count : C * v.m), pcg(ps) {
    rhs.resize(dim);
    if (kind == SolverKind::kPcg || kind == SolverKind::kMatrixFree) {
      if (ps.max_iterations < 1 || ps.max_iterations > kPcgMaxIterations)
        fail(ExitCode::kUsage, "--pcg-max-iterations: expected 1.." + std::to_string(kPcgMaxIterations) +
                                   ", got " + std::to_string(ps.max_iterations));
      if (!(ps.tolerance > 0 && ps.tolerance < 1))
        fail(ExitCode::kUsage, "--pcg-tolerance: expected a value in (0, 1), got " + std::to_string(ps.tolerance));
      minv.resize(static_cast<std::size_t>(kTile) * v.m);
      work.resize(static_cast<std::size_t>(3) * dim);
      if (kind == SolverKind::kMatrixFree) {
        if (!pool) pool = (own_pool = std::make_unique<WorkerPool>(1)).get();
        matrix_free = std::make_unique<ParallelMatrixFreeProduct<T, C>>(v, *pool);
        if (free) {
          blocks = free_blocks(*free, v.m);
          if (blocks.blocks > HostMaximaFor<C>::kCameras)
            fail(ExitCode::kInputMalformed, "--solver matrix-free: " + std::to_string(blocks.blocks) +
                                                " preconditioner blocks of free parameters, more than the kernels' " +
                                                std::to_string(HostMaximaFor<C>::kCameras));
          const std::size_t padded = C * static_cast<std::size_t>(blocks.blocks);
          schur_blocks.resize(static_cast<std::size_t>(kTile) * v.m);
          pad_e.resize(padded);
          pad_x.resize(padded);
          pad_minv.resize(C * padded);
          work.resize(3 * padded);
          full_p.resize(C * static_cast<std::size_t>(v.m));
          full_q.resize(full_p.size());
        }
      } else if (pool) {
        parallel_product = std::make_unique<ParallelTileProduct<T, C>>(v, *pool);
      }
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
    // The upper triangle of P^T S P (P = identity without free parameters): tile (j, k), j <= k, puts
    // entry (r, c) at (a, b) = (index of a_j[r], index of a_k[c]); a diagonal tile is all of S_jj, so only
    // its entries with a <= b are kept; an off-diagonal one lands at (min, max) and, when a == b (two
    // images sharing a parameter), counts twice, as S_jk + S_jk^T does. Held parameters drop out.
    const int pairs = v.num_pairs();
    const auto at = [&](int cam, int p) { return free ? free->index[C * cam + p] : C * cam + p; };
    std::vector<std::array<int, 3>> contributions;  // (tile entry, row, col)
    for (int p = 0; p < pairs; ++p) {
      const int j = v.pair_cam[2 * p], kk = v.pair_cam[2 * p + 1];
      for (int r = 0; r < C; ++r)
        for (int c = 0; c < C; ++c) {
          const int a = at(j, r), b = at(kk, c), q = kTile * p + C * r + c;
          if (a < 0 || b < 0 || (j == kk && a > b)) continue;
          contributions.push_back({q, std::min(a, b), std::max(a, b)});
          if (j != kk && a == b) contributions.push_back({q, a, a});
        }
    }
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(contributions.size());
    for (const auto& t : contributions) trip.emplace_back(t[1], t[2], 1.0);
    sparse.resize(dim, dim);
    sparse.setFromTriplets(trip.begin(), trip.end());
    sparse.makeCompressed();
    value_index.assign(static_cast<std::size_t>(pairs) * kTile, -1);
    std::vector<char> assigned(sparse.nonZeros(), 0);
    for (const auto& t : contributions) {
      const int* rows = sparse.innerIndexPtr();
      const int begin = sparse.outerIndexPtr()[t[2]], end = sparse.outerIndexPtr()[t[2] + 1];
      const int slot = static_cast<int>(std::lower_bound(rows + begin, rows + end, t[1]) - rows);
      if (!assigned[slot] && value_index[t[0]] < 0) {
        value_index[t[0]] = slot;
        assigned[slot] = 1;
      } else {
        value_added.emplace_back(t[0], slot);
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

  // Tile values into the fixed pattern (sparse path).
  void scatter(const T* tiles) {
    double* values = sparse.valuePtr();
    const std::size_t entries = static_cast<std::size_t>(vis.num_pairs()) * kTile;
    for (std::size_t q = 0; q < entries; ++q)
      if (value_index[q] >= 0) values[value_index[q]] = double(tiles[q]);
    for (const auto& [q, slot] : value_added) values[slot] += double(tiles[q]);
  }

  // The sparse solve over free parameters: (P^T S P) d_theta = P^T e, d_a = P d_theta.
  bool solve_free(const T* tiles, const T* e, T* delta_a) {
    scatter(tiles);
    cholmod.factorize(sparse);
    if (cholmod.info() != Eigen::Success) return false;
    sum_copies(*free, e, rhs_d.data());
    rhs_d = cholmod.solve(rhs_d);
    if (cholmod.info() != Eigen::Success || !rhs_d.allFinite()) return false;
    free_step.assign(rhs_d.data(), rhs_d.data() + dim);
    for (std::size_t r = 0; r < free->index.size(); ++r)
      delta_a[r] = free->index[r] >= 0 ? T(rhs_d[free->index[r]]) : T(0);
    return true;
  }

  // q = P^T S P p over the padded blocks (padding: q = p, so the padded system is block-diagonal with an
  // identity block there, whose right-hand side and solution are 0).
  void free_product(const T* p, T* q) const {
    for (std::size_t r = 0; r < free->index.size(); ++r)
      full_p[r] = free->index[r] >= 0 ? p[blocks.slot[free->index[r]]] : T(0);
    (*matrix_free)(full_p.data(), full_q.data());
    for (std::size_t i = 0; i < blocks.used.size(); ++i) q[i] = blocks.used[i] ? T(0) : p[i];
    for (std::size_t r = 0; r < free->index.size(); ++r)
      if (free->index[r] >= 0) q[blocks.slot[free->index[r]]] += full_q[r];
  }
  struct FreeOperator {
    const Impl* solver;
    void operator()(const T* p, T* q) const { solver->free_product(p, q); }
  };

  // Block-Jacobi over the groups of free parameters (derivation in the header, "Matrix-free over theta"): a
  // group of one image j takes D_j = S_jj at the copies; a shared group sums U*_j at the copies and takes
  // off t_i(a)^T V*_i^-1 t_i(b) in one pass over the points in point order (abp: A then B per observation,
  // W_ij row r = A^T B at r). Padding places get 1 on the diagonal.
  bool free_preconditioner(const T* ustar, const T* vinv, const T* abp) {
    std::fill(pad_minv.begin(), pad_minv.end(), T(0));
    const auto block_of = [&](int q) { return blocks.slot[q] / C; };
    const auto at = [&](int a, int b) -> T& {
      return pad_minv[kTile * static_cast<std::size_t>(block_of(a)) + C * (blocks.slot[a] % C) + blocks.slot[b] % C];
    };
    bool any_shared = false;
    for (int j = 0; j < vis.m; ++j)
      for (int r = 0; r < C; ++r) {
        const int a = free->index[C * j + r];
        if (a < 0) continue;
        const bool shared = blocks.shared[block_of(a)];
        any_shared = any_shared || shared;
        for (int c = 0; c < C; ++c) {
          const int b = free->index[C * j + c];
          if (b < 0 || block_of(a) != block_of(b)) continue;
          at(a, b) += (shared ? ustar : schur_blocks.data())[kTile * static_cast<std::size_t>(j) + C * r + c];
        }
      }
    std::vector<std::pair<int, std::array<T, 3>>> t;  // (parameter, t_i of it) of the point in hand
    for (int i = 0; any_shared && i < vis.n; ++i) {
      t.clear();
      for (int k = vis.point_ptr[i]; k < vis.point_ptr[i + 1]; ++k) {
        const int j = vis.point_cam[k];
        const T* A = abp + sba::j_block(C) * static_cast<std::size_t>(k);
        const T* B = A + sba::a_block(C);
        for (int r = 0; r < C; ++r) {
          const int a = free->index[C * j + r];
          if (a < 0 || !blocks.shared[block_of(a)]) continue;
          auto e = std::find_if(t.begin(), t.end(), [&](const auto& x) { return x.first == a; });
          if (e == t.end()) e = t.insert(t.end(), {a, {T(0), T(0), T(0)}});
          for (int c = 0; c < 3; ++c) e->second[c] += A[r] * B[c] + A[C + r] * B[3 + c];
        }
      }
      const T* vi = vinv + sba::kVBlock * static_cast<std::size_t>(i);
      for (const auto& [a, ta] : t) {
        T u[3];
        for (int r = 0; r < 3; ++r) u[r] = vi[3 * r] * ta[0] + vi[3 * r + 1] * ta[1] + vi[3 * r + 2] * ta[2];
        for (const auto& [b, tb] : t)
          if (block_of(a) == block_of(b)) at(a, b) -= tb[0] * u[0] + tb[1] * u[1] + tb[2] * u[2];
      }
    }
    for (std::size_t i = 0; i < blocks.used.size(); ++i)
      if (!blocks.used[i]) pad_minv[kTile * (i / C) + (C + 1) * (i % C)] = T(1);
    T block[kTile];
    for (int g = 0; g < blocks.blocks; ++g) {
      std::copy(pad_minv.begin() + kTile * g, pad_minv.begin() + kTile * (g + 1), block);
      if (!sba::invert_preconditioner_block<T, C>(block, pad_minv.data() + kTile * static_cast<std::size_t>(g))) return false;
    }
    return true;
  }

  // The matrix-free solve over free parameters: PCG on (P^T S P) d_theta = P^T e in the padded blocks.
  bool solve_free_matrix_free(const T* ustar, const T* A, const T* B, const T* vinv, const T* e, T* delta_a,
                              const T* abp, int max_iterations) {
    if (!matrix_free->prepare(ustar, A, B, vinv, schur_blocks.data(), abp, false) ||
        !free_preconditioner(ustar, vinv, abp))
      return false;
    std::fill(pad_e.begin(), pad_e.end(), T(0));
    for (std::size_t r = 0; r < free->index.size(); ++r)
      if (free->index[r] >= 0) pad_e[blocks.slot[free->index[r]]] += e[r];
    sba::PcgReport<T> rep{};
    const FreeOperator op{this};
    const sba::SbaStatus st = sba::pcg_iterate<T, C * HostMaximaFor<C>::kCameras, kPcgMaxIterations, FreeOperator, C>(
        static_cast<int>(pad_e.size()), op, pad_minv.data(), pad_e.data(), T(pcg.tolerance),
        max_iterations > 0 ? std::min(max_iterations, pcg.max_iterations) : pcg.max_iterations, pad_x.data(),
        work.data(), &rep, T(pcg.model_tolerance));
    iterations = rep.iterations;
    converged = rep.converged;
    if (st != sba::SbaStatus::kOk) return false;
    free_step.resize(dim);
    for (int q = 0; q < dim; ++q) {
      free_step[q] = double(pad_x[blocks.slot[q]]);
      if (!std::isfinite(free_step[q])) return false;
    }
    for (std::size_t r = 0; r < free->index.size(); ++r)
      delta_a[r] = free->index[r] >= 0 ? pad_x[blocks.slot[free->index[r]]] : T(0);
    return true;
  }

  bool solve_matrix_free(const T* ustar, const T* A, const T* B, const T* vinv, const T* e, T* delta_a,
                         const T* abp, int max_iterations) {
    iterations = 0;
    converged = false;
    if (free) return solve_free_matrix_free(ustar, A, B, vinv, e, delta_a, abp, max_iterations);
    if (!matrix_free->prepare(ustar, A, B, vinv, minv.data(), abp)) return false;
    sba::PcgReport<T> rep{};
    const sba::SbaStatus st =
        sba::pcg_iterate<T, C * HostMaximaFor<C>::kCameras, kPcgMaxIterations, ParallelMatrixFreeProduct<T, C>, C>(
            dim, *matrix_free, minv.data(), e, T(pcg.tolerance),
            max_iterations > 0 ? std::min(max_iterations, pcg.max_iterations) : pcg.max_iterations, rhs.data(),
            work.data(), &rep, T(pcg.model_tolerance));
    iterations = rep.iterations;
    converged = rep.converged;
    return st == sba::SbaStatus::kOk && finite_step(delta_a);
  }

  // delta_a = the solve's result (rhs), false if any of it is not finite.
  bool finite_step(T* delta_a) const {
    for (int i = 0; i < dim; ++i) {
      if (!std::isfinite(static_cast<double>(rhs[i]))) return false;
      delta_a[i] = rhs[i];
    }
    return true;
  }

  bool solve(const T* tiles, const T* e, T* delta_a) {
    if (kind == SolverKind::kMatrixFree) return false;  // no tiles: solve_matrix_free is its solve
    if (free) return solve_free(tiles, e, delta_a);
    const int pairs = vis.num_pairs();
    for (int i = 0; i < dim; ++i) rhs[i] = e[i];
    iterations = 0;
    if (kind == SolverKind::kPcg) {
      sba::PcgReport<T> rep{};
      sba::SbaStatus st;
      if (parallel_product) {
        parallel_product->set_tiles(tiles);
        st = sba::pcg_solve_with<T, HostMaximaFor<C>::kCameras, HostMaximaFor<C>::kPairs, kPcgMaxIterations, ParallelTileProduct<T, C>, C>(
            vis.m, pairs, vis.diag_pair.data(), tiles, *parallel_product, e, T(pcg.tolerance), pcg.max_iterations,
            rhs.data(), minv.data(), work.data(), &rep, T(pcg.model_tolerance));
      } else {
        st = sba::pcg_solve<T, HostMaximaFor<C>::kCameras, HostMaximaFor<C>::kPairs, kPcgMaxIterations, C>(
            vis.m, pairs, vis.pair_cam.data(), vis.diag_pair.data(), tiles, e, T(pcg.tolerance), pcg.max_iterations,
            rhs.data(), minv.data(), work.data(), &rep, T(pcg.model_tolerance));
      }
      iterations = rep.iterations;
      if (st != sba::SbaStatus::kOk) return false;
    } else if (kind == SolverKind::kKernel) {
      std::fill(rowmajor.begin(), rowmajor.end(), T(0));
      for (int p = 0; p < pairs; ++p) {
        const int j = vis.pair_cam[2 * p], k = vis.pair_cam[2 * p + 1];
        for (int r = 0; r < C; ++r)
          for (int c = 0; c < C; ++c)
            rowmajor[static_cast<std::size_t>(C * j + r) * dim + C * k + c] = tiles[kTile * p + C * r + c];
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
        const T* t = tiles + kTile * p;
        for (int c = 0; c < C; ++c)
          for (int r = 0; r < C; ++r) dense(C * j + r, C * k + c) = t[C * r + c];
      }
      Eigen::LLT<Eigen::Ref<Matrix>, Eigen::Upper> llt(dense);
      if (llt.info() != Eigen::Success) return false;
      llt.solveInPlace(rhs);
    } else {
      scatter(tiles);
      cholmod.factorize(sparse);  // a non-positive pivot (S not SPD) sets info() to NumericalIssue
      if (cholmod.info() != Eigen::Success) return false;
      for (int i = 0; i < dim; ++i) rhs_d[i] = double(e[i]);
      rhs_d = cholmod.solve(rhs_d);
      if (cholmod.info() != Eigen::Success) return false;
      for (int i = 0; i < dim; ++i) rhs[i] = T(rhs_d[i]);
    }
    return finite_step(delta_a);
  }
};

template <class T, int C>
ReducedSolver<T, C>::ReducedSolver(SolverKind kind, const Visibility& vis, const PcgSettings& pcg, WorkerPool* pool,
                                const FreeParameters* free)
    : impl_(new Impl(resolve_solver(kind, vis), vis, pcg, pool, free)) {}
template <class T, int C>
ReducedSolver<T, C>::~ReducedSolver() = default;
template <class T, int C>
bool ReducedSolver<T, C>::solve(const T* tiles, const T* e, T* delta_a) {
  return impl_->solve(tiles, e, delta_a);
}

template <class T, int C>
bool ReducedSolver<T, C>::solve_matrix_free(const T* ustar, const T* A, const T* B, const T* vinv, const T* e,
                                         T* delta_a, const T* abp, int max_iterations) {
  return impl_->solve_matrix_free(ustar, A, B, vinv, e, delta_a, abp, max_iterations);
}

template <class T, int C>
bool ReducedSolver<T, C>::last_converged() const {
  return impl_->converged;
}

template <class T, int C>
int ReducedSolver<T, C>::last_iterations() const {
  return impl_->iterations;
}

template <class T, int C>
const std::vector<double>& ReducedSolver<T, C>::free_step() const {
  return impl_->free_step;
}

template class ReducedSolver<float, sba::kCnp>;
template class ReducedSolver<double, sba::kCnp>;
template class ReducedSolver<float, sba::kOpencvCnp>;
template class ReducedSolver<double, sba::kOpencvCnp>;

}  // namespace lmhls::ba
