#pragma once
// exp(A) of a small matrix by Higham's scaling and squaring (SIAM J. Matrix Anal. Appl. 26, 2005) exactly as Eigen's
// MatrixFunctions does it (the Pade degree 3, 5, 7, 9 or 13 from A's 1-norm, the same coefficients, the same
// scaling), on small_products and a Gaussian elimination of its own: at 14 x 14 Eigen's dynamic version spends more in
// its gemm's packing and its blocked LU than in the arithmetic.
#include <array>

#include "engine/modes/small_products.hpp"

namespace nnm {

class MatrixExponential {
 public:
  explicit MatrixExponential(int dimension);

  // exp(A) into result (dimension x dimension, not aliasing A). Throws IntegrationError when A is not finite or the
  // Pade denominator is singular.
  void compute(const RowMatrix& A, RowMatrix& result);

 private:
  void pade(const RowMatrix& A, int degree);  // U_, V_ of degree 3, 5, 7 or 9
  void pade13(const RowMatrix& A);
  void solve(RowMatrix& result);  // (V - U)^-1 (V + U), partial pivoting

  std::array<RowMatrix, 4> even_powers_;  // A^2, A^4, A^6, A^8
  RowMatrix scaled_, U_, V_, work_, denominator_;
};

}  // namespace nnm
