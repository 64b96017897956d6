// Which of the parameters of each camera the adjuster moves, and which of them are one parameter: the map
// from the per-image camera vectors a_j (angle-axis, translation, then the model's intrinsics: f, k1, k2 for
// a BAL camera; fx, fy, cx, cy and four distortion terms for the OpenCV models) to the free vector theta
// that is really optimised.
//
// A COLMAP camera shared by several images has one focal length and one distortion for all of them; a
// camera model without k2 (SIMPLE_RADIAL) or without distortion (SIMPLE_PINHOLE, PINHOLE) holds those at
// 0; a user may hold the focal length or the distortion fixed, as COLMAP's refine options do. All of it is
// a linear map a = P theta + a_fixed where every row of P is zero (the parameter is held) or one unit
// vector (it copies one free parameter): index[width j + p] = the free parameter that a_j[p] copies, or -1.
// BAL problems have the identity: every parameter of every camera free and its own.
//
// The adjuster keeps the per-image vectors a_j (the kernels' layout) and moves them by delta_a = P
// delta_theta, so copies of one free parameter start equal and stay equal to the bit.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace lmhls::ba {

struct FreeParameters {
  std::vector<int> index;  // `width` per camera: the free parameter a_j[p] copies, -1 = held at its start value
  int count = 0;           // free parameters
  int width = 9;           // parameters per camera: its model's (9 BAL; 14 the OpenCV models, opencv_camera.hpp)

  // Empty (no index): the identity of a problem of any size.
  bool identity() const { return index.empty(); }
};

// P^T v for a per-image vector v (width per camera): theta[q] = the sum of v over the copies of free parameter
// q (theta: f.count values). The reduced right-hand side and the gradient in theta.
template <class T>
void sum_copies(const FreeParameters& f, const T* v, double* theta) {
  for (int q = 0; q < f.count; ++q) theta[q] = 0;
  for (std::size_t r = 0; r < f.index.size(); ++r)
    if (f.index[r] >= 0) theta[f.index[r]] += double(v[r]);
}

// The free parameters in groups, for the block-Jacobi preconditioner of the matrix-free solve over them
// (reduced_solver.hpp). Parameters copied by exactly the same images form a group (an image's own pose, the
// shared intrinsics of one COLMAP camera; with the identity map, each camera's all). A group has at most
// width: every image of its set copies each of its parameters, each at a place of its own among the
// width (one parameter may fill several places, as a single focal length fills fx and fy, so there are at
// least as many places as parameters). Groups are numbered in the order of their first parameter; slot[q] = width g + s puts parameter q at place s of block g of a vector
// of width * blocks, whose unused places (used[] == 0) are padding.
struct FreeBlocks {
  std::vector<int> slot;     // f.count entries
  std::vector<char> used;    // width * blocks entries
  std::vector<char> shared;  // per block: its parameters are copied by more than one image
  int blocks = 0;
};
FreeBlocks free_blocks(const FreeParameters& f, int cameras);

// Checks `f` against a problem of `cameras` cameras: width entries per camera, each -1 or in [0, count), every
// free parameter copied at least once (a camera may copy one at several places: fx = fy). "" when it holds,
// else what is wrong (for an error line).
std::string free_parameters_violation(const FreeParameters& f, int cameras);

}  // namespace lmhls::ba
