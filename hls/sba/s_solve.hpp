// Algorithm 1, line 12: the reduced camera system S delta_a = e solved by a dense Cholesky factorisation
// S = U^T U (seed §3.6, where MAGMA does it on the GPU), then U^T y = e and U delta_a = y.
//
// Left-looking, column by column (j = 0 .. dim-1), in place in the upper triangle of S:
//   U_jj = sqrt(S_jj - sum_{k<j} U_kj^2),   U_ji = (S_ji - sum_{k<j} U_kj U_ki) / U_jj   (i > j).
// Every sum is an inner product over k < j fed one term per clock into L = FpuStructure<Fpu>::kAccumulatorLanes
// partial sums; RowUnroll of the U_ji of column j are computed side by side (RowUnroll = 9 is one camera's
// block row per pass, the "blocked" form of the seed's tiles), so the factorisation takes about
// dim^3 / (6 RowUnroll) clocks (sba_cycle_model.hpp). A pivot that is not positive (S not positive definite,
// which the LM loop treats as a failed step) returns kSingular.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/sba_layout.hpp"

namespace lmhls {
namespace sba {

constexpr int kSSolveRowUnroll = 9;

// @tparam MaxDim     largest dimension (9 x cameras); S holds dim x dim words row-major (stride dim)
// @param S           in: S (upper triangle read, lower ignored); out: U in the upper triangle
// @param rhs         in: e; out: delta_a
template <class T, int MaxDim, class Fpu = Kintex7Fpu200<T>, int RowUnroll = kSSolveRowUnroll>
SbaStatus s_solve(int dim, T S[MaxDim * MaxDim], T rhs[MaxDim]) {
  if (dim < 0 || dim > MaxDim) return SbaStatus::kTooLarge;
  constexpr int L = FpuStructure<Fpu>::kAccumulatorLanes;
CholeskyColumns:
  for (int j = 0; j < dim; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=9 max=MaxDim
    const T pivot = S[j * dim + j] - strided_dot<T, MaxDim, L>(S + j, dim, S + j, dim, j);
    if (!(pivot > T(0)) || !hls_isfinite(pivot)) return SbaStatus::kSingular;
    const T ujj = hls_sqrt(pivot);
    const T inv = T(1) / ujj;
    S[j * dim + j] = ujj;
  CholeskyRowBlocks:
    for (int i0 = j + 1; i0 < dim; i0 += RowUnroll) {
#pragma HLS LOOP_TRIPCOUNT min=0 max=MaxDim
    CholeskyRow:
      for (int u = 0; u < RowUnroll; ++u) {
#pragma HLS UNROLL
        const int i = i0 + u;
        if (i < dim) S[j * dim + i] = (S[j * dim + i] - strided_dot<T, MaxDim, L>(S + j, dim, S + i, dim, j)) * inv;
      }
    }
  }
  // U^T y = e (forward; column i of U read down to the diagonal), then U x = y (backward, rows of U).
ForwardRows:
  for (int i = 0; i < dim; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=9 max=MaxDim
    rhs[i] = (rhs[i] - strided_dot<T, MaxDim, L>(S + i, dim, rhs, 1, i)) / S[i * dim + i];
  }
BackwardRows:
  for (int i = dim - 1; i >= 0; --i) {
#pragma HLS LOOP_TRIPCOUNT min=9 max=MaxDim
    rhs[i] = (rhs[i] - strided_dot<T, MaxDim, L>(S + i * dim + i + 1, 1, rhs + i + 1, 1, dim - 1 - i)) /
             S[i * dim + i];
  }
  return SbaStatus::kOk;
}

}  // namespace sba
}  // namespace lmhls
