#pragma once
// Products of small row-major matrices (the monodromy's 2n x 2n, n a robot's DOF) without gemm's packing, which at
// these sizes costs Eigen's dynamic product as much as the arithmetic: two rows by two column pairs of the result in
// vector registers at a time, each entry summed over k in order (Eigen's gemm sums in blocks: results differ in the
// last bits only).
#include <Eigen/Core>

namespace nnm {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowBlock = Eigen::Ref<RowMatrix, 0, Eigen::OuterStride<>>;
using ConstRowBlock = Eigen::Ref<const RowMatrix, 0, Eigen::OuterStride<>>;

// How a product meets what C holds.
enum class Accumulate { overwrite, add };

// C = alpha X Y (overwrite) or C + alpha X Y (add); X r x k, Y k x c, C r x c and not aliasing X or Y. Throws
// std::invalid_argument on mismatched sizes.
void multiply(ConstRowBlock X, ConstRowBlock Y, RowBlock C, double alpha = 1.0,
              Accumulate accumulate = Accumulate::overwrite);

}  // namespace nnm
