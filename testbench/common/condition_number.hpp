// The 2-norm condition number of a dense matrix (largest over smallest singular value, Eigen's JacobiSVD):
// the tolerance of a backward-stable solve is cond x eps. Compiled once (condition_number.cpp): the
// dynamic-size SVD is seconds of compile time in each test file that would instantiate it.
#pragma once

#include <Eigen/Core>

namespace lmhls::test {

double condition_number(const Eigen::MatrixXd& M);

}  // namespace lmhls::test
