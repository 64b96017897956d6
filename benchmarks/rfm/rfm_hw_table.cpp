// Prints the modeled hardware latency and DSP of both architectures at 20/96/573 matches in float and
// double, with the iteration counts our core takes on the synthetic data, beside the seed's Table 8.
// With --csv FILE also writes per-stage cycles for scripts/plot_rfm_stages.py.
#include <cstdio>
#include <fstream>
#include <string>

#include "hls/rfm/rfm_cycle_model.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

int main(int argc, char** argv) {
  std::string csv_path;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--csv") csv_path = argv[i + 1];
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "source,arch,precision,matches,stage,cycles\n";
  }
  const struct { int n, case1, case2; double ms; } seed_table[] = {{20, 22, 12, 4.768}, {96, 20, 14, 4.919}, {573, 16, 14, 6.860}};
  std::printf("%-8s %-7s %-7s %6s %6s %6s %10s %10s %9s %6s\n", "matches", "arch", "prec", "iters", "case1", "case2",
              "cycles", "latency_ms", "vs_seed", "DSP");
  for (const auto& row : seed_table) {
    // The seed's own hardware model at its own iteration counts (Table 8), then our core's runs.
    const auto e = lmhls::rfm_seed_cycle_estimate<float, lmhls::Kintex7Fpu200<float>>(row.n, row.case1, row.case2);
    std::printf("%-8d %-7s %-7s %6d %6d %6d %10ld %10.3f %9s %6d   (paper: %.3f ms)\n", row.n, "seed*", "float",
                row.case1 + row.case2, row.case1, row.case2, e.total, e.total / 2e5, "1.00x", e.dsp, row.ms);
    if (csv)
      for (int s = 0; s < lmhls::kRfmStageCount; ++s)
        csv << "seed_table8,seed,float," << row.n << "," << lmhls::kRfmStageNames[s] << "," << e.per_stage[s] << "\n";
    lmhls::TwoViewSpec spec;
    spec.matches = row.n;
    spec.seed = static_cast<std::uint64_t>(row.n);
    const lmhls::TwoView tv = lmhls::make_two_view(spec);
    const Eigen::Matrix3d F0 = lmhls::eight_point_fundamental(tv.noisy);
    for (auto arch : {lmhls::RfmArch::kSeed, lmhls::RfmArch::kStream})
      for (auto prec : {lmhls::Precision::kFloat, lmhls::Precision::kDouble}) {
        lmhls::RefineOptions o;
        o.arch = arch;
        o.precision = prec;
        const lmhls::RefineResult r = lmhls::refine_fundamental(tv.noisy, F0, o);
        const auto& hw = r.hw_model;
        std::printf("%-8d %-7s %-7s %6d %6d %6d %10ld %10.4f %8.1fx %6d\n", row.n, hw.arch.c_str(), hw.precision.c_str(),
                    r.iterations, r.case1, r.case2, hw.cycles, hw.latency_ms, row.ms / hw.latency_ms, hw.dsp_estimate);
        if (csv)
          for (const auto& [name, cycles] : hw.per_stage)
            csv << "ours," << hw.arch << "," << hw.precision << "," << row.n << "," << name << "," << cycles << "\n";
      }
  }
  // Roofline of the one memory step (the iterations read only on-chip buffers) and the buffers' BRAM.
  std::printf("\nmatch load over gmem (512-bit words), KC705 DDR3-1600 at %.0f%% of %.1f GB/s, 200 MHz:\n",
              lmhls::Kc705Memory::kEfficiency * 100, lmhls::Kc705Memory::kPeakBytesPerSecond / 1e9);
  std::printf("%-8s %-7s %9s %9s %9s %9s %-10s %8s\n", "matches", "prec", "compute", "port", "dram", "load",
              "bound", "BRAM18K");
  for (int n : {20, 96, 573, 1024})
    for (int p = 0; p < 2; ++p) {
      const auto e = p == 0 ? lmhls::rfm_stream_cycle_estimate<float, lmhls::Kintex7Fpu200<float>>(n, 1, 0)
                            : lmhls::rfm_stream_cycle_estimate<double, lmhls::Kintex7Fpu200<double>>(n, 1, 0);
      std::printf("%-8d %-7s %9ld %9ld %9ld %9ld %-10s %8ld\n", n, p == 0 ? "float" : "double", e.load.compute_cycles,
                  e.load.port_cycles, e.load.dram_cycles, e.load.cycles(),
                  e.load.bandwidth_bound() ? "bandwidth" : "compute", e.bram18k);
    }
  std::printf("(stream tops, 1024-match buffers; BRAM18K of %ld on the KC705. Every LM iteration reads only\n"
              " on-chip buffers: 0 external bytes, compute-bound.)\n\n",
              lmhls::Kc705Memory::kBram18kBlocks);
  std::printf("seed* = the seed architecture's model at the paper's own iteration counts (Table 8, KC705 row);\n"
              "vs_seed = paper's measured latency / modeled latency; clock 200 MHz (Kintex7Fpu200).\n");
  return 0;
}
