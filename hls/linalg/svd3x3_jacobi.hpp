// 3x3 singular value decomposition by one-sided Jacobi rotations (Hestenes 1958; Golub & Van Loan,
// "Matrix Computations", §8.6.3), the seed's correction operator (§IV.4, eqs. 8-9).
//
// Columns a_p, a_q of B = A V are made orthogonal by a plane rotation applied on the right: with
// alpha = |a_p|^2, beta = |a_q|^2, gamma = a_p . a_q, zeta = (beta - alpha) / (2 gamma),
// t = sign(zeta) / (|zeta| + sqrt(1 + zeta^2)), c = 1 / sqrt(1 + t^2), s = c t, the rotated pair is
// orthogonal. Sweeping the pairs (0,1), (0,2), (1,2) converges quadratically; a fixed number of sweeps
// (static loop bound, constant latency as in the seed's Fig. 10) reaches working precision for 3x3.
// After the sweeps B = U diag(sigma), sigma_k = |b_k|, sorted descending with V's columns.
//
// The rank-2 correction never needs U: X' = X V diag(1,1,0) V^T = X - (X v_3) v_3^T = X - b_3 v_3^T.
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

// Sweeps that bring a 3x3 one-sided Jacobi to working precision (quadratic convergence: 6 suffice for
// double from any start; tests in testbench/linalg check ill-conditioned and repeated singular values).
constexpr int kSvd3Sweeps = 6;

template <class T>
struct Svd3 {
  T B[3][3];   // A V: column k is sigma_k u_k
  T V[3][3];   // right singular vectors (columns)
  T sigma[3];  // descending
};

template <class T>
inline void svd3x3_jacobi(const T A[3][3], Svd3<T>& out) {
SvdInit:
  for (int r = 0; r < 3; ++r) {
  SvdInitColumns:
    for (int c = 0; c < 3; ++c) {
#pragma HLS UNROLL
      out.B[r][c] = A[r][c];
      out.V[r][c] = r == c ? T(1) : T(0);
    }
  }
SvdSweeps:
  for (int sweep = 0; sweep < kSvd3Sweeps; ++sweep) {
  SvdPairs:
    for (int pair = 0; pair < 3; ++pair) {
      const int p = pair == 2 ? 1 : 0;
      const int q = pair == 0 ? 1 : 2;
      T alpha = T(0), beta = T(0), gamma = T(0);
    SvdPairNorms:
      for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
        alpha = alpha + out.B[r][p] * out.B[r][p];
        beta = beta + out.B[r][q] * out.B[r][q];
        gamma = gamma + out.B[r][p] * out.B[r][q];
      }
      // Already orthogonal to working precision (this includes a zero column, gamma = 0): no rotation.
      // The test is relative, so columns of very different norms (ill-conditioned X) still rotate.
      if (!(hls_abs(gamma) > T(NumericTraits<T>::kEps) * hls_sqrt(alpha * beta))) continue;
      const T zeta = (beta - alpha) / (T(2) * gamma);
      const T root = hls_sqrt(T(1) + zeta * zeta);
      const T t = zeta >= T(0) ? T(T(1) / (zeta + root)) : T(T(-1) / (root - zeta));
      const T c = T(1) / hls_sqrt(T(1) + t * t);
      const T s = c * t;
    SvdRotate:
      for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
        const T bp = out.B[r][p], bq = out.B[r][q];
        out.B[r][p] = c * bp - s * bq;
        out.B[r][q] = s * bp + c * bq;
        const T vp = out.V[r][p], vq = out.V[r][q];
        out.V[r][p] = c * vp - s * vq;
        out.V[r][q] = s * vp + c * vq;
      }
    }
  }
SvdNorms:
  for (int k = 0; k < 3; ++k) {
#pragma HLS UNROLL
    out.sigma[k] = hls_sqrt(out.B[0][k] * out.B[0][k] + out.B[1][k] * out.B[1][k] + out.B[2][k] * out.B[2][k]);
  }
  // Sort descending by a fixed network of three compare-exchanges: (0,1), (1,2), (0,1).
SvdSort:
  for (int stage = 0; stage < 3; ++stage) {
    const int i = stage == 1 ? 1 : 0;
    const int j = i + 1;
    if (out.sigma[i] < out.sigma[j]) {
      const T ts = out.sigma[i];
      out.sigma[i] = out.sigma[j];
      out.sigma[j] = ts;
    SvdSwapColumns:
      for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
        const T tb = out.B[r][i];
        out.B[r][i] = out.B[r][j];
        out.B[r][j] = tb;
        const T tv = out.V[r][i];
        out.V[r][i] = out.V[r][j];
        out.V[r][j] = tv;
      }
    }
  }
}

// Left singular vectors from B: u_k = b_k / sigma_k where sigma_k is not negligible; missing columns are
// completed to an orthonormal basis (u_3 = u_1 x u_2; for rank <= 1 an axis orthogonal to u_1).
template <class T>
inline void svd3x3_left_vectors(const Svd3<T>& svd, T U[3][3]) {
  const T floor = T(8) * T(NumericTraits<T>::kEps) * svd.sigma[0];
  bool have[3];
SvdLeftColumns:
  for (int k = 0; k < 3; ++k) {
    have[k] = svd.sigma[k] > floor && svd.sigma[k] > T(0);
    const T inv = have[k] ? T(T(1) / svd.sigma[k]) : T(0);
  SvdLeftRows:
    for (int r = 0; r < 3; ++r) U[r][k] = svd.B[r][k] * inv;
  }
  if (!have[0]) {
  SvdLeftIdentity:
    for (int r = 0; r < 3; ++r) U[r][0] = r == 0 ? T(1) : T(0);
  }
  if (!have[1]) {
    // The coordinate axis least aligned with u_1, orthogonalised against it.
    int axis = 0;
  SvdLeftAxis:
    for (int r = 1; r < 3; ++r)
      if (hls_abs(U[r][0]) < hls_abs(U[axis][0])) axis = r;
    const T proj = U[axis][0];
    T norm2 = T(0);
  SvdLeftOrtho:
    for (int r = 0; r < 3; ++r) {
      U[r][1] = (r == axis ? T(1) : T(0)) - proj * U[r][0];
      norm2 = norm2 + U[r][1] * U[r][1];
    }
    const T inv = T(1) / hls_sqrt(norm2);
  SvdLeftNormalise:
    for (int r = 0; r < 3; ++r) U[r][1] = U[r][1] * inv;
  }
  if (!have[2]) {
    U[0][2] = U[1][0] * U[2][1] - U[2][0] * U[1][1];
    U[1][2] = U[2][0] * U[0][1] - U[0][0] * U[2][1];
    U[2][2] = U[0][0] * U[1][1] - U[1][0] * U[0][1];
  }
}

}  // namespace lmhls
