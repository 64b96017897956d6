// Types of the refine-fundamental-matrix (RFM) kernel.
#pragma once

#include "hls/lm/lm_types.hpp"

namespace lmhls {

// Architectures of the RFM kernel; both run on the same LM core (hls/lm/lm_core.hpp).
enum class RfmArch : int {
  kSeed = 0,    // the seed's design: 9 entries of F (8 free), SVD rank-2 correction, forward-difference J
  kStream = 1,  // orthonormal representation F = U diag(1, s, 0) V^T, analytic J, one fused pass per iteration
};

enum class RfmResidual : int {
  kSymmetric = 0,  // symmetric epipolar distance (seed eq. 11)
  kSampson = 1,    // Sampson (first-order geometric) distance
};

// Run-time parameters of one refinement.
//
// The host normalises each image's points by a similarity (Hartley); distances in image k then are
// scale_k times pixel distances. weight1 = 1/scale_1^2 and weight2 = 1/scale_2^2 put the residuals back in
// pixels of the original images, so the kernel minimises the pixel objective exactly while computing in
// well-conditioned coordinates. weight1 = weight2 = 1 is the seed's unweighted residual.
template <class T>
struct RfmParams {
  RfmResidual residual = RfmResidual::kSymmetric;
  T weight1 = T(1);
  T weight2 = T(1);
  LmSettings<T> lm;
};

template <class T>
struct RfmResult {
  LmResult<T> lm;
  int matches = 0;
};

}  // namespace lmhls
