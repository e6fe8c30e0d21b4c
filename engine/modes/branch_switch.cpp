#include "engine/modes/branch_switch.hpp"

#include <Eigen/SVD>
#include <stdexcept>

namespace nnm {

Eigen::VectorXd bifurcating_direction(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& tangent) {
  const Eigen::Index n = jacobian.rows();
  if (jacobian.cols() != n + 1 || tangent.size() != n + 1 || n < 1)
    throw std::invalid_argument("bifurcating_direction: J must be n x (n + 1) and t of size n + 1");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeFullV);
  // Singular values descend: column n is J's exact null vector, column n - 1 the one that vanishes at the branch point.
  const Eigen::VectorXd a = svd.matrixV().col(n - 1), b = svd.matrixV().col(n);
  return (tangent.dot(b) * a - tangent.dot(a) * b).normalized();
}

}  // namespace nnm
