// Stage 5 (seed Table 2, Table 4, Fig. 5-6): A = J^T W J and g = J^T W f.
//
// W = diag(rho'(f_i^2)) is the IRLS weight of a robust loss (identity for plain least squares). It is
// applied as sqrt(w_i) to row i of J and to f_i, after which A and g are plain inner products over the
// residuals: the upper triangle of A (P(P+1)/2 products, mirrored) and g (P products), each through an
// L-lane accumulator (L = adder latency) so one term enters per clock.
#pragma once

#include "hls/common/accumulator.hpp"
#include "hls/common/hls_math.hpp"
#include "hls/common/robust_loss.hpp"

namespace lmhls {

template <class T, int P, int M>
inline void apply_robust_weights(T J[P][M], const T f[M], T fw[M], int n, RobustLoss loss, const T& scale) {
WeightRows:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=M
#pragma HLS PIPELINE II=1
    const T root = loss == RobustLoss::kNone ? T(1) : hls_sqrt(robust_weight(loss, T(f[i] * f[i]), scale));
    fw[i] = root * f[i];
  WeightColumns:
    for (int k = 0; k < P; ++k) {
#pragma HLS UNROLL
      J[k][i] = root * J[k][i];
    }
  }
}

template <class T, int P, int M, int Lanes>
inline void stage5_normal_equations(const T J[P][M], const T fw[M], int n, T A[P][P], T g[P]) {
NormalRows:
  for (int r = 0; r < P; ++r) {
  NormalColumns:
    for (int c = r; c < P; ++c) {
      const T a = inner_product<T, M, Lanes>(J[r], J[c], n);
      A[r][c] = a;
      A[c][r] = a;
    }
  }
Gradient:
  for (int r = 0; r < P; ++r) {
    g[r] = inner_product<T, M, Lanes>(J[r], fw, n);
  }
}

}  // namespace lmhls
