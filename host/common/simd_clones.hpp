// LMHLS_SIMD_CLONES: compile a kernel's C-simulation twice, for the x86-64 baseline and for AVX2, chosen at
// load time by the CPU (GCC function multiversioning, target_clones). `flatten` inlines the whole kernel
// into each clone, so no code compiled for AVX2 is shared with the baseline path and the build stays
// portable. AVX2 without FMA: no contraction, so both clones compute the same roundings and the same
// result (the kernels' accumulator lanes are independent sums; the vector width does not change their
// order). Used by the template path (host/rfm/refine.cpp) and by the C-simulation of the shipped tops of
// the same kernel (host/device), so the two backends run the same machine code for the same arithmetic.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(LMHLS_NO_MULTIVERSION)
#define LMHLS_SIMD_CLONES __attribute__((flatten, target_clones("avx2", "default")))
#else
#define LMHLS_SIMD_CLONES
#endif
