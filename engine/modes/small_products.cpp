#include "engine/modes/small_products.hpp"

#include <stdexcept>
#include <string>

namespace nnm {

namespace {

// Rows x (Packets x Width) entries of C from Rows rows of X and Packets x Width columns of Y; Width 2 vectorises, 1 is
// an odd last column.
template <int Rows, int Packets, int Width>
void product_block(const double* x, Eigen::Index ldx, const double* y, Eigen::Index ldy, Eigen::Index depth, double* c,
                   Eigen::Index ldc, double alpha, Accumulate accumulate) {
  using Packet = Eigen::Matrix<double, Width, 1>;
  Packet sum[Rows][Packets];
  for (auto& row : sum)
    for (Packet& s : row) s.setZero();
  for (Eigen::Index k = 0; k < depth; ++k) {
    Packet y_k[Packets];
    for (int p = 0; p < Packets; ++p) y_k[p] = Eigen::Map<const Packet>(y + k * ldy + Width * p);
    for (int r = 0; r < Rows; ++r) {
      const double x_rk = x[r * ldx + k];
      for (int p = 0; p < Packets; ++p) sum[r][p] += x_rk * y_k[p];
    }
  }
  for (int r = 0; r < Rows; ++r)
    for (int p = 0; p < Packets; ++p) {
      Eigen::Map<Packet> out(c + r * ldc + Width * p);
      if (accumulate == Accumulate::add) out += alpha * sum[r][p];
      else out = alpha * sum[r][p];
    }
}

// Rows rows of C: column pairs two at a time, then the last pair and an odd last column (larger blocks spill).
template <int Rows>
void product_rows(const double* x, Eigen::Index ldx, ConstRowBlock Y, double* c, Eigen::Index ldc, double alpha,
                  Accumulate accumulate) {
  const Eigen::Index cols = Y.cols(), depth = Y.rows(), ldy = Y.outerStride();
  Eigen::Index j = 0;
  for (; j + 4 <= cols; j += 4)
    product_block<Rows, 2, 2>(x, ldx, Y.data() + j, ldy, depth, c + j, ldc, alpha, accumulate);
  if (j + 2 <= cols) product_block<Rows, 1, 2>(x, ldx, Y.data() + j, ldy, depth, c + j, ldc, alpha, accumulate), j += 2;
  if (j < cols) product_block<Rows, 1, 1>(x, ldx, Y.data() + j, ldy, depth, c + j, ldc, alpha, accumulate);
}

}  // namespace

void multiply(ConstRowBlock X, ConstRowBlock Y, RowBlock C, double alpha, Accumulate accumulate) {
  if (X.cols() != Y.rows() || C.rows() != X.rows() || C.cols() != Y.cols())
    throw std::invalid_argument("multiply: sizes " + std::to_string(X.rows()) + "x" + std::to_string(X.cols()) +
                                " times " + std::to_string(Y.rows()) + "x" + std::to_string(Y.cols()) + " into " +
                                std::to_string(C.rows()) + "x" + std::to_string(C.cols()));
  const Eigen::Index ldx = X.outerStride(), ldc = C.outerStride();
  Eigen::Index i = 0;
  for (; i + 2 <= X.rows(); i += 2)
    product_rows<2>(X.data() + i * ldx, ldx, Y, C.data() + i * ldc, ldc, alpha, accumulate);
  if (i < X.rows()) product_rows<1>(X.data() + i * ldx, ldx, Y, C.data() + i * ldc, ldc, alpha, accumulate);
}

}  // namespace nnm
