// The integrator's dense LU solver (engine/sundials/dense_lu_solver) against Eigen's PartialPivLU, an independent
// implementation: the same solutions on a system that needs row interchanges, and a singular matrix refused as a
// recoverable failure.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/sundials/context.hpp"
#include "engine/sundials/dense_lu_solver.hpp"
#include "engine/sundials/nvector.hpp"

namespace nnm {
namespace {

// A as SUNDIALS' dense matrix (column-major, as Eigen's).
SUNMatrix dense_matrix(SUNContext context, const Eigen::MatrixXd& A) {
  SUNMatrix matrix = SUNDenseMatrix(A.rows(), A.cols(), context);
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(matrix), A.rows(), A.cols()) = A;
  return matrix;
}

TEST(DenseLu, SolvesAsEigensPartialPivotingLuWhereRowsMustBeInterchanged) {
  SundialsContext context;
  const int n = 18;  // the state of a 4-DOF closed loop
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(
      n, n, [](Eigen::Index i, Eigen::Index j) { return std::sin(1.0 + 18.0 * i + j) + (i == j ? 4.0 : 0.0); });
  A(0, 0) = 0.0;  // the first pivot must come from another row
  A(5, 5) = 1e-3;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const Eigen::VectorXd expected = A.partialPivLu().solve(b);

  SUNMatrix matrix = dense_matrix(context.get(), A);
  SUNLinearSolver solver = make_dense_lu_solver(context.get(), n);
  NVector x(context.get(), n), rhs(context.get(), b);
  ASSERT_EQ(SUNLinSolSetup(solver, matrix), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(solver, matrix, x.get(), rhs.get(), 0.0), SUNLS_SUCCESS);
  // Both are backward stable and A's condition number is 21 (JacobiSVD): they agree to about n cond eps = 1e-13.
  EXPECT_LT((x.values() - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((A * x.values() - b).norm(), 1e-13 * b.norm());
  SUNLinSolFree(solver);
  SUNMatDestroy(matrix);
}

TEST(DenseLu, ASingularMatrixIsARecoverableFactorisationFailure) {
  SundialsContext context;
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(6, 6, [](Eigen::Index i, Eigen::Index j) { return std::cos(i + 6.0 * j); });
  A.col(3).setZero();  // a zero column: every candidate pivot of that step is zero
  SUNMatrix matrix = dense_matrix(context.get(), A);
  SUNLinearSolver solver = make_dense_lu_solver(context.get(), 6);
  EXPECT_EQ(SUNLinSolSetup(solver, matrix), SUNLS_LUFACT_FAIL);
  SUNLinSolFree(solver);
  SUNMatDestroy(matrix);
}

}  // namespace
}  // namespace nnm
