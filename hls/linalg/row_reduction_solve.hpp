// Solve M y = b by row reduction (Gaussian elimination to echelon form, then back substitution), the
// seed's stage-7 method (its ref. [7], Lay, "Linear Algebra and Its Applications", §1.2), with partial
// pivoting: at column j the row with the largest |entry| becomes the pivot row, which keeps every
// multiplier |l| <= 1. A pivot |p| <= tol * max_k |M_kk| (tol = P * machine epsilon) or a non-finite one
// reports the system as singular (false, y untouched).
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

template <class T, int P>
inline bool row_reduction_solve(const T M[P][P], const T b[P], T y[P]) {
  T R[P][P + 1];
#pragma HLS ARRAY_PARTITION variable=R complete dim=2
  T scale = T(0);
RowReduceLoad:
  for (int i = 0; i < P; ++i) {
  RowReduceLoadColumns:
    for (int c = 0; c < P; ++c) R[i][c] = M[i][c];
    R[i][P] = b[i];
    scale = hls_max(scale, hls_abs(M[i][i]));
  }
  const T tol = T(P) * T(NumericTraits<T>::kEps) * scale;

RowReduceColumns:
  for (int j = 0; j < P; ++j) {
    int pivot = j;
  RowReducePivotSearch:
    for (int i = j + 1; i < P; ++i)
      if (hls_abs(R[i][j]) > hls_abs(R[pivot][j])) pivot = i;
    if (!hls_isfinite(R[pivot][j]) || !(hls_abs(R[pivot][j]) > tol)) return false;
    if (pivot != j) {
    RowReduceSwap:
      for (int c = 0; c <= P; ++c) {
#pragma HLS UNROLL
        const T t = R[j][c];
        R[j][c] = R[pivot][c];
        R[pivot][c] = t;
      }
    }
    const T inv_pivot = T(1) / R[j][j];
  RowReduceEliminate:
    for (int i = j + 1; i < P; ++i) {
      const T l = R[i][j] * inv_pivot;
    RowReduceEliminateColumns:
      for (int c = j; c <= P; ++c) {
#pragma HLS PIPELINE II=1
        R[i][c] = R[i][c] - l * R[j][c];
      }
    }
  }
  T w[P];
RowReduceBack:
  for (int ii = 0; ii < P; ++ii) {
    const int i = P - 1 - ii;
    T s = R[i][P];
  RowReduceBackSum:
    for (int c = i + 1; c < P; ++c) s = s - R[i][c] * w[c];
    w[i] = s / R[i][i];
  }
RowReduceCopy:
  for (int i = 0; i < P; ++i) {
    if (!hls_isfinite(w[i])) return false;
    y[i] = w[i];
  }
  return true;
}

}  // namespace lmhls
