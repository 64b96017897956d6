// What `--solver auto` runs, and when it changes its mind.
//
// The two solvers of a large S do different work per LM step. The factorisation forms S (Y = W V*^-1 per
// observation, one 9x9 product per term of the S-tile engine) and factors it (CHOLMOD); its cost per step
// is fixed by the layout. The matrix-free PCG forms nothing: it sets up its Schur-Jacobi preconditioner
// once per step and then pays one product (A and B streamed once) per CG iteration, so its cost is
// setup + k * product, where k, the CG iterations a step takes, depends on the conditioning of S and is
// not known before CG runs (3 a step on the 2000-camera banded benchmark problem, 81 on the 500-camera
// one). The two are equal at the break-even count
//   k* = (sparse step - setup) / product.
// auto starts matrix-free and keeps a running budget of k* CG iterations per step taken so far; a solve
// that would overrun it is stopped there and its step is solved again by the factorisation, which auto
// uses from then on (the switch re-linearises, because the tile layout keeps Y where A and B were). This is
// the ski-rental rule: when the factorisation was right from the start, the run has paid at most one
// extra step's worth of it (the budget spent on CG) plus the switch; when matrix-free was right, it
// never switches. The rule needs no constant beyond the model of the two costs below.
//
// The model prices each step by the operations it streams, weighted by the time one of them takes on the
// host (nanoseconds, Release build, x86-64, one thread; measured with `lmhls ba P --solver S --threads 1
// --json`, host_step_time_s divided by the counts, points in the adjuster's order, on the banded and
// collection problems of scripts/bench_ba.sh at 500 and 2000 cameras: docs/ba.md, "auto"). Only their
// ratios matter. The factorisation's flops come from CHOLMOD's analysis of S's block pattern (one node per
// camera): a scalar factor of 9x9 blocks takes 9^3 times the block pattern's flops and 9^2 times its entries.
#pragma once

#include <string>

#include "host/ba/reduced_solver.hpp"
#include "host/ba/visibility.hpp"

namespace lmhls::ba {

struct SolverCosts {
  double factor_flops = 0, factor_entries = 0;  // of CHOLMOD's LL^T of S (9x9 blocks, scalar counts)
  double sparse_step_s = 0;   // Y, the S tiles, the factorisation and its two triangular solves
  double setup_s = 0;         // matrix-free, per step: the Schur-Jacobi blocks
  double product_s = 0;       // matrix-free, per CG iteration
  double break_even() const { return product_s > 0 ? (sparse_step_s - setup_s) / product_s : 0; }
};

// The model of the header for this layout (pairs and term counts are enough; no term lists needed).
SolverCosts solver_costs(const Visibility& vis);

struct AutoChoice {
  SolverKind kind = SolverKind::kSparse;
  std::string why;
  // kMatrixFree: the CG iterations per step below which it stays cheaper than the factorisation (k* of the
  // header); 0 = no switch (the S tiles run on a top, or the choice is not by cost).
  double break_even = 0;
};

// Dense while S is at least half full and m <= 1000 (Ladybug: 84 % full, dense wins). With the S tiles on a
// shipped top (tiles_required) they are formed anyway: CHOLMOD while S has at most 20000 tiles, else pcg on
// them. Otherwise matrix-free with the budget of the header: by the model's weights k* >= 2.96 on every
// layout (each observation has its own term of S, so forming S costs more than a product and a set-up), so
// the matrix-free start is always the cheaper bet.
AutoChoice auto_choice(const Visibility& vis, bool tiles_required);

// The sentence auto's log and JSON give for the switch at LM step `step`, after `used` CG iterations.
std::string auto_switch_reason(const AutoChoice& choice, int step, long used);

}  // namespace lmhls::ba
