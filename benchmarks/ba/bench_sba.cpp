// Google Benchmark: the S-tile engine alone and whole bundle adjustments in C-simulation, on synthetic
// problems (host/ba/synthetic.hpp). Reports terms per second for the engine.
#include <benchmark/benchmark.h>

#include <vector>

#include "hls/sba/s_tile_engine.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/sba_kernels.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"

namespace {

lmhls::ba::BalProblem synthetic(int cameras) {
  lmhls::ba::SyntheticOptions o;
  o.cameras = cameras;
  o.points = 100 * cameras;
  o.seed = 3;
  return lmhls::ba::make_synthetic(o).initial;
}

void BM_STileEngine(benchmark::State& state) {
  using Mx = lmhls::ba::HostMaxima;
  const auto p = synthetic(static_cast<int>(state.range(0)));
  const auto v = lmhls::ba::build_visibility(p);
  std::vector<double> U(81 * v.m, 1.0), Y(27 * v.nnz, 0.5), W(27 * v.nnz, 0.25), S(81 * v.num_pairs());
  for (auto _ : state) {
    lmhls::sba::s_tile_engine<double, Mx::kCameras, Mx::kObs, Mx::kPairs, Mx::kTerms>(
        v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(), U.data(),
        Y.data(), W.data(), S.data());
    benchmark::DoNotOptimize(S.data());
  }
  state.counters["terms"] = v.num_terms();
  state.counters["terms_per_s"] =
      benchmark::Counter(static_cast<double>(v.num_terms()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_STileEngine)->Arg(16)->Arg(100)->Arg(500)->Unit(benchmark::kMillisecond);

void BM_BundleAdjust(benchmark::State& state) {
  const auto p = synthetic(static_cast<int>(state.range(0)));
  lmhls::ba::BaOptions o;
  o.max_iterations = 5;
  o.solver = state.range(1) ? lmhls::ba::SolverKind::kSparse : lmhls::ba::SolverKind::kDense;
  int iterations = 0;
  for (auto _ : state) {
    const auto r = lmhls::ba::bundle_adjust(p, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.final_cost);
  }
  state.counters["lm_iterations"] = iterations;
}
BENCHMARK(BM_BundleAdjust)->Args({16, 0})->Args({16, 1})->Args({100, 0})->Args({100, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
