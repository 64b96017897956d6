// Vitis HLS top rfm_lm_seed_double_m1024: RFM LM core, architecture `seed`, double, at most 1024 matches.
// Interface pragmas only; everything else is the kernel template. The matches stream in over one AXI
// master; F_init, F_out, the counters and the costs are a few words each and sit in the AXI4-Lite
// register map with the scalars (arrays are allowed on s_axilite).
#include "hls/tops/rfm_lm_seed_double_m1024.hpp"

#include "hls/rfm/rfm_kernel.hpp"

namespace cfg = lmhls::tops::rfm_lm_seed_double_m1024_config;
// The m_axi depth as a plain constexpr name: the form UG1399 documents for pragma arguments.
using cfg::kMatchWords;

extern "C" int rfm_lm_seed_double_m1024(const double matches[cfg::kMaxMatches][4],
                                        const double f_init[lmhls::tops::kRfmFWords],
                                        double f_out[lmhls::tops::kRfmFWords],
                                        int counters[lmhls::tops::kRfmCounterWords],
                                        double costs[lmhls::tops::kRfmCostWords], int n, int residual,
                                        double weight1, double weight2, int solver, int loss, double loss_scale,
                                        double tau, double epsilon, int max_iterations, double fd_relative_step) {
#pragma HLS INTERFACE mode=m_axi port=matches bundle=gmem offset=slave depth=kMatchWords
#pragma HLS INTERFACE mode=s_axilite port=matches bundle=control
#pragma HLS INTERFACE mode=s_axilite port=f_init bundle=control
#pragma HLS INTERFACE mode=s_axilite port=f_out bundle=control
#pragma HLS INTERFACE mode=s_axilite port=counters bundle=control
#pragma HLS INTERFACE mode=s_axilite port=costs bundle=control
#pragma HLS INTERFACE mode=s_axilite port=n bundle=control
#pragma HLS INTERFACE mode=s_axilite port=residual bundle=control
#pragma HLS INTERFACE mode=s_axilite port=weight1 bundle=control
#pragma HLS INTERFACE mode=s_axilite port=weight2 bundle=control
#pragma HLS INTERFACE mode=s_axilite port=solver bundle=control
#pragma HLS INTERFACE mode=s_axilite port=loss bundle=control
#pragma HLS INTERFACE mode=s_axilite port=loss_scale bundle=control
#pragma HLS INTERFACE mode=s_axilite port=tau bundle=control
#pragma HLS INTERFACE mode=s_axilite port=epsilon bundle=control
#pragma HLS INTERFACE mode=s_axilite port=max_iterations bundle=control
#pragma HLS INTERFACE mode=s_axilite port=fd_relative_step bundle=control
#pragma HLS INTERFACE mode=s_axilite port=return bundle=control
  lmhls::RfmParams<double> params;
  params.residual = static_cast<lmhls::RfmResidual>(residual);
  params.weight1 = weight1;
  params.weight2 = weight2;
  params.lm.tau = tau;
  params.lm.epsilon = epsilon;
  params.lm.max_iterations = max_iterations;
  params.lm.solver = static_cast<lmhls::LmSolver>(solver);
  params.lm.loss = static_cast<lmhls::RobustLoss>(loss);
  params.lm.loss_scale = loss_scale;
  params.lm.fd_relative_step = fd_relative_step;
  const lmhls::RfmResult<double> r =
      lmhls::rfm_lm_kernel<double, cfg::kMaxMatches, lmhls::RfmArch::kSeed>(matches, n, f_init, params, f_out);
  counters[lmhls::tops::kRfmCounterIterations] = r.lm.counters.iterations;
  counters[lmhls::tops::kRfmCounterCase1] = r.lm.counters.case1;
  counters[lmhls::tops::kRfmCounterCase2] = r.lm.counters.case2;
  costs[lmhls::tops::kRfmCostInitial] = r.lm.cost_initial;
  costs[lmhls::tops::kRfmCostFinal] = r.lm.cost_final;
  costs[lmhls::tops::kRfmCostMu] = r.lm.mu_final;
  return static_cast<int>(r.lm.status);
}
