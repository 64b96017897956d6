// The C-simulation entry of an RFM top: a host function that calls the top's extern "C" function, compiled
// in the same translation unit as the top (host/device/CMakeLists.txt generates it), so that the entry of a
// stream top carries the template path's AVX2 clone (host/common/simd_clones.hpp) with the whole top
// inlined into it. The parameters are those of every RFM top (hls/tops/rfm_lm_top_interface.hpp), arrays
// as pointers; the backend calls the entry, the entry calls the top.
#pragma once

#include "hls/rfm/rfm_match_buffer.hpp"
#include "host/common/simd_clones.hpp"

#define LMHLS_RFM_TOP_PARAMETERS(T)                                                                          \
  const ::lmhls::RfmMatchWord<T>*matches, const T *f_init, T *f_out, int *counters, T *costs, int n,         \
      int residual, T weight1, T weight2, int solver, int loss, T loss_scale, T tau, T epsilon,             \
      int max_iterations, T fd_relative_step
#define LMHLS_RFM_TOP_ARGUMENTS                                                                              \
  matches, f_init, f_out, counters, costs, n, residual, weight1, weight2, solver, loss, loss_scale, tau,    \
      epsilon, max_iterations, fd_relative_step

// Declares lmhls::device::csim_<name>.
#define LMHLS_DECLARE_RFM_CSIM_ENTRY(name, arch, scalar, parts) int csim_##name(LMHLS_RFM_TOP_PARAMETERS(scalar));
// Defines it, with `attributes` (LMHLS_SIMD_CLONES for a stream top, as the template path's stream kernel).
#define LMHLS_DEFINE_RFM_CSIM_ENTRY(name, scalar, attributes)                                                \
  attributes int csim_##name(LMHLS_RFM_TOP_PARAMETERS(scalar)) { return ::name(LMHLS_RFM_TOP_ARGUMENTS); }
