// Sizes, status codes and the data layout shared by every SBA kernel (seed §3.1).
//
// BAL camera model (Snavely et al.): cnp = 9 camera parameters (angle-axis rotation w[3], translation t[3],
// focal length f, radial distortion k1, k2), pnp = 3 point parameters, mnp = 2 measurement coordinates.
//
// Layout (seed §3.1, "compressed column storage" of the visibility mask, no value array):
//   cam_ptr[m + 1]        observations of camera j are o = cam_ptr[j] .. cam_ptr[j+1]-1
//   obs_point[nnz]        point index i of observation o (ascending within a camera)
//   obs_camera[nnz]       camera index j of observation o (redundant with cam_ptr; saves a search)
// and its transpose, a per-point list of observation indices, so point-side sums (V_i, eps_b, delta_b) read
// their terms without scattering writes:
//   point_ptr[n + 1], point_obs[nnz]   observations of point i are point_obs[point_ptr[i] .. point_ptr[i+1]-1]
// Everything indexed by an observation is stored contiguously in observation (CCS) order, one fixed-size
// block per observation: measured / predicted / error (2), A_ij (2x9), B_ij (2x3), W_ij and Y_ij (9x3).
// Per-camera blocks: parameters (9), U_j and U*_j (9x9), eps_a and e_j (9). Per point: parameters (3),
// V_i, V*_i and V*_i^-1 (3x3), eps_b (3). All matrices row-major.
//
// The S-tile engine additionally reads the camera-pair list built once by the host (the sparsity does not
// change between iterations): pair p = (pair_cam[2p], pair_cam[2p+1]) with j <= k (upper triangle only),
// its common points as "terms" t = pair_ptr[p] .. pair_ptr[p+1]-1, each term naming the observation of
// Y_ij (term_y[t], camera j) and of W_ik (term_w[t], camera k) of the same point i. Diagonal pairs (j, j)
// are always present; pairs without a common point are never listed.
#pragma once

namespace lmhls {
namespace sba {

constexpr int kCnp = 9;  // camera parameters
constexpr int kPnp = 3;  // point parameters
constexpr int kMnp = 2;  // measurement coordinates

constexpr int kABlock = kMnp * kCnp;  // A_ij, 2x9
constexpr int kBBlock = kMnp * kPnp;  // B_ij, 2x3
constexpr int kUBlock = kCnp * kCnp;  // U_j, S_jk, 9x9
constexpr int kVBlock = kPnp * kPnp;  // V_i, 3x3
constexpr int kWBlock = kCnp * kPnp;  // W_ij, Y_ij, 9x3
constexpr int kJBlock = kABlock + kBBlock;  // A_ij then B_ij, one observation's Jacobian (matrix_free_product.hpp)

// The same blocks for a camera model of Cnp parameters (jacobian.hpp, opencv_camera.hpp): the kernels after
// the Jacobian take Cnp as a template parameter (default kCnp, the BAL model the shipped tops are built for).
constexpr int a_block(int cnp) { return kMnp * cnp; }
constexpr int u_block(int cnp) { return cnp * cnp; }
constexpr int w_block(int cnp) { return cnp * kPnp; }
constexpr int j_block(int cnp) { return a_block(cnp) + kBBlock; }

enum class SbaStatus : int {
  kOk = 0,
  kTooLarge = 1,   // a runtime size exceeds the template maximum the kernel was built for
  kNonFinite = 2,  // a non-finite value was produced (point on the camera plane, overflow)
  kSingular = 3,   // a V*_i block is not positive definite
  kBadLayout = 4,  // a pair or term record contradicts the layout (packed S-tile engine, its packing)
  kCostOverflow = 5,  // projection_error: every squared residual finite, their sum not (the errors are
                      // valid; a robust loss, which grows slower, may still give a finite cost)
};

// Jacobian mode (Algorithm 1 line 3): analytic blocks, or the seed's finite differences (§3.3).
enum class JacobianMode : int { kAnalytic = 0, kCentralDifference = 1 };

// Damping of Algorithm 1 line 6: the seed adds mu to the diagonal; the Marquardt/Ceres variant adds
// mu * clamp(diag(U), lo, hi), which is invariant to the very different scales of f, k1 and k2.
enum class DampingMode : int { kAdditive = 0, kDiagonal = 1 };

}  // namespace sba
}  // namespace lmhls
