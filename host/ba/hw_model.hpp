// The modeled hardware cost of a bundle adjustment (hls/sba/sba_cycle_model.hpp, pcg_cycle_model.hpp): the
// fields of BaResult that ba_report.hpp's hw_model block reports.
#pragma once

#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/visibility.hpp"

namespace lmhls::ba {

// One iteration on the layout `vis` at the Kintex-7 FPU of precision T (float or double), on `part`'s
// memory and budgets (res.part): per step (hw_model, with a "total" row), the clock, the S-tile engine, the
// engine and linearisation variants that fit the part and the balanced engine, the largest on-chip buffer,
// the PCG datapath (pcg_model), and the dense Cholesky kernel as the modeled reduced solve (s_solve_model
// "dense_cholesky").
template <class T>
void fill_hw_model(const Visibility& vis, device::Part part, BaResult& res);

// After a run that used pcg: the modeled s_solve becomes the PCG datapath at the run's mean CG iterations per
// step (s_solve_model "pcg", cg_iterations_per_step), and the total and the part's design's iteration cycles follow. Does
// nothing for the other solvers or a run without iterations.
void model_pcg_solve(BaResult& res);

}  // namespace lmhls::ba
