// C-simulation CPU time of one refinement (host wrapper + kernel), per architecture, precision and size,
// on the synthetic data of the tests (0.5 px noise, 8-point start). Run: scripts/bench_rfm.sh
#include <benchmark/benchmark.h>

#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

void BM_Refine(benchmark::State& state) {
  lmhls::TwoViewSpec spec;
  spec.matches = static_cast<int>(state.range(0));
  spec.seed = static_cast<std::uint64_t>(state.range(0));
  const lmhls::TwoView tv = lmhls::make_two_view(spec);
  const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
  lmhls::RefineOptions o;
  o.arch = state.range(1) == 0 ? lmhls::RfmArch::kSeed : lmhls::RfmArch::kStream;
  o.precision = state.range(2) == 0 ? lmhls::Precision::kDouble : lmhls::Precision::kFloat;
  int iterations = 0;
  for (auto _ : state) {
    const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, F0, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.F.data());
  }
  state.counters["lm_iterations"] = iterations;
  state.SetLabel(std::string(o.arch == lmhls::RfmArch::kSeed ? "seed" : "stream") + "/" +
                 (o.precision == lmhls::Precision::kDouble ? "double" : "float"));
}

BENCHMARK(BM_Refine)
    ->ArgNames({"n", "arch", "float"})
    ->ArgsProduct({{20, 96, 573}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
