#include "host/ba/auto_solver.hpp"

#include <cstdio>
#include <vector>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

namespace lmhls::ba {
namespace {

// Host nanoseconds per operation (header: how they were measured). Each is a middle value of the range the
// four problems gave, which the access pattern spreads: gathers over a photo collection's cameras miss the
// cache more than over a banded sequence's.
constexpr double kNsYPerObservation = 35;        // Y_ij = W_ij V*_i^-1: 25 (banded) .. 57 (collection 2000)
constexpr double kNsPerTerm = 80;                // a term Y_ij W_ik^T of the S-tile engine: 61 .. 104
// CHOLMOD (supernodal factorisation, scatter of the tiles into its pattern, two solves): time = a flops +
// b nnz(L) solved on the banded and collection 500-camera problems (a = 0.047 ns, b = 55 ns) and rounded;
// it is within 3 % of the banded 2000-camera problem's time and 24 % under the collection's.
constexpr double kNsPerFactorFlop = 0.05;
constexpr double kNsPerFactorEntry = 55;
constexpr double kNsSetupPerObservation = 41;    // the Schur-Jacobi term of one observation
constexpr double kNsProductPerObservation = 25;  // A p and A^T (B z) of one observation: 24 .. 25

constexpr long kTopPcgPairs = 20000;

// CHOLMOD's flop count and nnz(L) for the m x m pattern of S's tiles.
void block_factor_counts(const Visibility& vis, double* flops, double* entries) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(vis.num_pairs());
  for (int p = 0; p < vis.num_pairs(); ++p)
    trip.emplace_back(vis.pair_cam[2 * p], vis.pair_cam[2 * p + 1], 1.0);
  Eigen::SparseMatrix<double> pattern(vis.m, vis.m);
  pattern.setFromTriplets(trip.begin(), trip.end());
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper> llt;
  llt.cholmod().print = 0;
  llt.analyzePattern(pattern);
  *flops = llt.cholmod().fl;
  *entries = llt.cholmod().lnz;
}

}  // namespace

SolverCosts solver_costs(const Visibility& vis) {
  SolverCosts c;
  double block_flops = 0, block_entries = 0;
  if (vis.m > 0) block_factor_counts(vis, &block_flops, &block_entries);
  c.factor_flops = 729.0 * block_flops;
  c.factor_entries = 81.0 * block_entries;
  const double nnz = vis.nnz, terms = vis.num_terms();
  c.sparse_step_s = 1e-9 * (kNsYPerObservation * nnz + kNsPerTerm * terms + kNsPerFactorFlop * c.factor_flops +
                            kNsPerFactorEntry * c.factor_entries);
  c.setup_s = 1e-9 * kNsSetupPerObservation * nnz;
  c.product_s = 1e-9 * kNsProductPerObservation * nnz;
  return c;
}

AutoChoice auto_choice(const Visibility& vis, bool tiles_required) {
  const double tiles = 0.5 * vis.m * (vis.m + 1.0);
  const double density = vis.num_pairs() / tiles;
  char buf[400];
  if (vis.m <= 1000 && density >= 0.5) {
    std::snprintf(buf, sizeof buf, "dense: %d cameras <= 1000 and S %.0f%% full (>= 50%%)", vis.m, 100 * density);
    return {SolverKind::kDense, buf, 0};
  }
  if (tiles_required) {
    if (vis.num_pairs() <= kTopPcgPairs) {
      std::snprintf(buf, sizeof buf, "sparse: S %.1f%% full, %d tiles <= %ld (the S tiles run on the top)",
                    100 * density, vis.num_pairs(), kTopPcgPairs);
      return {SolverKind::kSparse, buf, 0};
    }
    std::snprintf(buf, sizeof buf,
                  "pcg: S %.1f%% full, %d tiles > %ld (factorisation too costly; the S tiles run on the top)",
                  100 * density, vis.num_pairs(), kTopPcgPairs);
    return {SolverKind::kPcg, buf, 0};
  }
  const SolverCosts c = solver_costs(vis);
  const double k = c.break_even();
  std::snprintf(buf, sizeof buf,
                "matrix-free: S %.1f%% full, %d tiles; cheaper than CHOLMOD's step (%.3g s modeled: %.3g Gflop "
                "factor, %.1f terms per observation) while CG takes fewer than %.1f iterations a step (%.3g s "
                "each, set-up %.3g s); past that budget auto switches to sparse",
                100 * density, vis.num_pairs(), c.sparse_step_s, 1e-9 * c.factor_flops,
                vis.nnz > 0 ? double(vis.num_terms()) / vis.nnz : 0.0, k, c.product_s, c.setup_s);
  return {SolverKind::kMatrixFree, buf, k};
}

std::string auto_switch_reason(const AutoChoice& choice, int step, long used) {
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "then sparse from LM step %d: matrix-free's CG had used %ld iterations by then, past its budget of "
                "%.1f a step, beyond which CHOLMOD's step is cheaper",
                step, used, choice.break_even);
  return buf;
}

}  // namespace lmhls::ba
