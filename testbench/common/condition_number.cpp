#include "testbench/common/condition_number.hpp"

#include <Eigen/SVD>

namespace lmhls::test {

double condition_number(const Eigen::MatrixXd& M) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  return svd.singularValues()(0) / svd.singularValues().tail(1)(0);
}

}  // namespace lmhls::test
