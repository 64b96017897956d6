// The seed's correction operator (§IV.3, eqs. 8-9): X' = U diag(s1, s2, 0) V^T, the nearest rank-2
// matrix to X in Frobenius norm (Eckart–Young). With the one-sided Jacobi SVD, X' = X - (X v3) v3^T.
#pragma once

#include "hls/linalg/svd3x3_jacobi.hpp"

namespace lmhls {

template <class T>
inline void rank2_correction(const T X[3][3], T Xc[3][3]) {
  Svd3<T> svd;
  svd3x3_jacobi(X, svd);
CorrectionRows:
  for (int r = 0; r < 3; ++r) {
  CorrectionColumns:
    for (int c = 0; c < 3; ++c) {
#pragma HLS UNROLL
      Xc[r][c] = X[r][c] - svd.B[r][2] * svd.V[c][2];
    }
  }
}

}  // namespace lmhls
