#include "host/device/rfm_top.hpp"

#include <string>

#include "hls/rfm/rfm_match_buffer.hpp"
#include "host/common/errors.hpp"
#include "host/device/rfm_csim_entry.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/run_top.hpp"
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every RFM top shares (hls/tops/rfm_lm_top_interface.hpp), its arrays as pointers.
template <class T>
using RfmTopFunction = int (*)(LMHLS_RFM_TOP_PARAMETERS(T));

using CsimTops = TopTable<RfmTop, RfmTopFunction>;

}  // namespace
LMHLS_SHIPPED_RFM_TOPS(LMHLS_DECLARE_RFM_CSIM_ENTRY)
namespace {

const CsimTops& csim_tops() {
  static const CsimTops table = [] {
    CsimTops t;
#define LMHLS_ADD_RFM_TOP(name, arch, scalar, parts)                                                            \
  t.add(RfmTop{#name, RfmArch::arch, sizeof(scalar) == 4, tops::name##_config::kMaxMatches,                   \
               tops::name##_config::kMatchWords, tops::name##_config::kMatchII},                              \
        &csim_##name, parts);
    LMHLS_SHIPPED_RFM_TOPS(LMHLS_ADD_RFM_TOP)
#undef LMHLS_ADD_RFM_TOP
    return t;
  }();
  return table;
}

// The arguments of one call of an RFM top, owned here, and the call that points at them.
template <class T>
struct RfmTopArguments {
  std::vector<RfmMatchWord<T>> words;  // the port's whole depth, as a co-simulation reads it
  T f_init[9] = {}, costs[3] = {};
  int counters[3] = {};
  int n = 0, residual = 0, solver = 0, loss = 0, max_iterations = 0;
  T weight1 = T(0), weight2 = T(0), loss_scale = T(0), tau = T(0), epsilon = T(0), fd_step = T(0);

  // with_words: allocate the match port's buffer (a call); without, only the sizes (the transfer model).
  RfmTopArguments(const RfmTop& top, int n_matches, const RfmParams<T>& p, bool with_words)
      : words(with_words ? static_cast<std::size_t>(top.match_words) : 0), n(n_matches), residual(static_cast<int>(p.residual)),
        solver(static_cast<int>(p.lm.solver)), loss(static_cast<int>(p.lm.loss)), max_iterations(p.lm.max_iterations),
        weight1(p.weight1), weight2(p.weight2), loss_scale(p.lm.loss_scale), tau(p.lm.tau), epsilon(p.lm.epsilon),
        fd_step(p.lm.fd_relative_step) {}

  // In signature order (hls/tops/rfm_lm_top_interface.hpp); only the words holding the n matches move.
  TopCall call(const RfmTop& top, T F_out[9]) {
    using K = TopArg::Kind;
    const std::size_t match_bytes = static_cast<std::size_t>(rfm_match_words<T>(n)) * sizeof(RfmMatchWord<T>);
    return TopCall{top.name,
                   {{K::kIn, "matches", words.data(), match_bytes},
                    {K::kIn, "f_init", f_init, sizeof f_init},
                    {K::kOut, "f_out", F_out, 9 * sizeof(T)},
                    {K::kOut, "counters", counters, sizeof counters},
                    {K::kOut, "costs", costs, sizeof costs},
                    {K::kScalar, "n", &n, sizeof n},
                    {K::kScalar, "residual", &residual, sizeof residual},
                    {K::kScalar, "weight1", &weight1, sizeof weight1},
                    {K::kScalar, "weight2", &weight2, sizeof weight2},
                    {K::kScalar, "solver", &solver, sizeof solver},
                    {K::kScalar, "loss", &loss, sizeof loss},
                    {K::kScalar, "loss_scale", &loss_scale, sizeof loss_scale},
                    {K::kScalar, "tau", &tau, sizeof tau},
                    {K::kScalar, "epsilon", &epsilon, sizeof epsilon},
                    {K::kScalar, "max_iterations", &max_iterations, sizeof max_iterations},
                    {K::kScalar, "fd_relative_step", &fd_step, sizeof fd_step}},
                   0};
  }
};

}  // namespace

const std::vector<RfmTop>& shipped_rfm_tops() { return csim_tops().tops; }

const RfmTop* rfm_top_holding(RfmArch arch, bool single_precision, Part part, int n) {
  const CsimTops& t = csim_tops();
  for (std::size_t k = 0; k < t.tops.size(); ++k)
    if (t.tops[k].arch == arch && t.tops[k].single_precision == single_precision && n <= t.tops[k].max_matches &&
        (t.parts[k] & part_mask(part)) != 0)
      return &t.tops[k];
  return nullptr;
}

const RfmTop& rfm_top_for(RfmArch arch, bool single_precision, Part part) {
  if (const RfmTop* t = rfm_top_holding(arch, single_precision, part, 0)) return *t;
  fail(ExitCode::kDeviceUnavailable, std::string("no shipped RFM top for architecture ") +
                                         (arch == RfmArch::kSeed ? "seed" : "stream") + " in " +
                                         (single_precision ? "float" : "double") + " for the " + part_spec(part).name +
                                         " (hls/tops/shipped_tops.txt lists the tops)");
}

template <class T>
TransferBytes rfm_top_transfer_bytes(const RfmTop& top, int n, const RfmParams<T>& params) {
  RfmTopArguments<T> a(top, n, params, false);
  T F_out[9];
  return transfer_bytes(a.call(top, F_out));
}

template <class T>
RfmResult<T> run_rfm_top(const DeviceOptions& options, const RfmTop& top, const T (*rows)[4], int n,
                         const T F_init[9], const RfmParams<T>& params, T F_out[9]) {
  if (n > top.max_matches)
    fail(ExitCode::kDeviceUnavailable,
         std::string("--backend ") + backend_name(options.backend) + ": " + std::to_string(n) +
             " matches exceed top " + top.name + "'s maximum of " + std::to_string(top.max_matches) +
             " (every LM iteration needs all of them, so they cannot be split into calls; use --backend "
             "template, or ship a top with a larger MaxMatches)");
  RfmTopArguments<T> a(top, n, params, true);
  pack_match_words<T>(rows, n, a.words.data(), top.match_words);
  for (int k = 0; k < 9; ++k) a.f_init[k] = F_init[k];
  TopCall call = a.call(top, F_out);
  run_top_call(options, call, [&] {
    return csim_tops().csim_entry<T>(top.name, "RFM")(a.words.data(), a.f_init, F_out, a.counters, a.costs, a.n,
                                                     a.residual, a.weight1, a.weight2, a.solver, a.loss,
                                                     a.loss_scale, a.tau, a.epsilon, a.max_iterations, a.fd_step);
  });
  if (call.status < static_cast<int>(LmStatus::kConverged) || call.status > static_cast<int>(LmStatus::kInvalidSize))
    fail(ExitCode::kDeviceUnavailable,
         std::string("top ") + top.name + " returned status " + std::to_string(call.status) + ", not an LM status");
  RfmResult<T> r;
  r.matches = n;
  r.lm.status = static_cast<LmStatus>(call.status);
  r.lm.counters.iterations = a.counters[tops::kRfmCounterIterations];
  r.lm.counters.case1 = a.counters[tops::kRfmCounterCase1];
  r.lm.counters.case2 = a.counters[tops::kRfmCounterCase2];
  r.lm.cost_initial = a.costs[tops::kRfmCostInitial];
  r.lm.cost_final = a.costs[tops::kRfmCostFinal];
  r.lm.mu_final = a.costs[tops::kRfmCostMu];
  return r;
}

template TransferBytes rfm_top_transfer_bytes<float>(const RfmTop&, int, const RfmParams<float>&);
template TransferBytes rfm_top_transfer_bytes<double>(const RfmTop&, int, const RfmParams<double>&);
template RfmResult<float> run_rfm_top<float>(const DeviceOptions&, const RfmTop&, const float (*)[4], int,
                                             const float[9], const RfmParams<float>&, float[9]);
template RfmResult<double> run_rfm_top<double>(const DeviceOptions&, const RfmTop&, const double (*)[4], int,
                                               const double[9], const RfmParams<double>&, double[9]);

}  // namespace lmhls::device
