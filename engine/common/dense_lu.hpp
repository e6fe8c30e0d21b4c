#pragma once
// P A = L U by Gaussian elimination with partial pivoting in A's own storage, and solves with the factors: plain loops
// down contiguous columns, which for the integrators' systems of 10 to 30 unknowns cost a tenth of Eigen's blocked LU
// and triangular solves (22 000 instructions for an 18 x 18 factorisation).
#include <Eigen/Core>
#include <vector>

namespace nnm {

class DenseLu {
 public:
  explicit DenseLu(int size = 0) { pivot_.reserve(static_cast<std::size_t>(size)); }
  // Factors the square A in place (L unit lower, U upper; row k swapped with pivot(k)); false at a zero pivot.
  bool factorize(Eigen::Ref<Eigen::MatrixXd> A);
  // b := A^-1 b, with lu the matrix factorize() left.
  void solve(const Eigen::Ref<const Eigen::MatrixXd>& lu, Eigen::Ref<Eigen::VectorXd> b) const;

 private:
  std::vector<Eigen::Index> pivot_;
};

}  // namespace nnm
