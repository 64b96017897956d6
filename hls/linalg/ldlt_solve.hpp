// Solve M y = b for a small symmetric positive definite M by Cholesky LDL^T (no square roots).
//
// For j = 0..P-1:  d_j = M_jj - sum_{k<j} L_jk^2 d_k,
//                  L_ij = (M_ij - sum_{k<j} L_ik L_jk d_k) / d_j      (i > j),
// then L z = b (forward), D w = z, L^T y = w (backward). Schedule (priced by ldlt_cycles in
// rfm_cycle_model.hpp): every inner sum is a pipelined loop whose running sum is a dependent chain (one
// adder latency per term after the products), and the rows of a column, the columns and the rows of each
// substitution run one after another. M is SPD iff every d_j > 0; a pivot
// d_j <= tol * max_k M_kk (tol = P * machine epsilon, the size of the rounding error of the sum) or a
// non-finite one means the system is numerically singular, reported as false with y untouched.
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

template <class T, int P>
inline bool ldlt_solve(const T M[P][P], const T b[P], T y[P]) {
  T L[P][P];
  T d[P];
  T inv_d[P];
#pragma HLS ARRAY_PARTITION variable=L complete dim=2
  T scale = T(0);
LdltScale:
  for (int k = 0; k < P; ++k) scale = hls_max(scale, hls_abs(M[k][k]));
  const T tol = T(P) * T(NumericTraits<T>::kEps) * scale;

LdltColumns:
  for (int j = 0; j < P; ++j) {
    T dj = M[j][j];
  LdltPivotSum:
    for (int k = 0; k < j; ++k) {
#pragma HLS PIPELINE II=1
      dj = dj - L[j][k] * L[j][k] * d[k];
    }
    if (!hls_isfinite(dj) || !(dj > tol)) return false;
    d[j] = dj;
    inv_d[j] = T(1) / dj;
    L[j][j] = T(1);
  LdltRows:
    for (int i = j + 1; i < P; ++i) {
      T s = M[i][j];
    LdltRowSum:
      for (int k = 0; k < j; ++k) {
#pragma HLS PIPELINE II=1
        s = s - L[i][k] * L[j][k] * d[k];
      }
      L[i][j] = s * inv_d[j];
    }
  }
  T z[P];
LdltForward:
  for (int i = 0; i < P; ++i) {
    T s = b[i];
  LdltForwardSum:
    for (int k = 0; k < i; ++k) {
#pragma HLS PIPELINE II=1
      s = s - L[i][k] * z[k];
    }
    z[i] = s;
  }
  T w[P];
LdltBackward:
  for (int ii = 0; ii < P; ++ii) {
    const int i = P - 1 - ii;
    T s = z[i] * inv_d[i];
  LdltBackwardSum:
    for (int k = i + 1; k < P; ++k) {
#pragma HLS PIPELINE II=1
      s = s - L[k][i] * w[k];
    }
    w[i] = s;
  }
LdltCopy:
  for (int i = 0; i < P; ++i) {
    if (!hls_isfinite(w[i])) return false;
    y[i] = w[i];
  }
  return true;
}

}  // namespace lmhls
