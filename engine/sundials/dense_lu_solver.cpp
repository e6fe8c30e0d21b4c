#include "engine/sundials/dense_lu_solver.hpp"

#include <Eigen/LU>
#include <new>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/sundials/nvector.hpp"

namespace nnm {
namespace {

struct DenseLu {
  explicit DenseLu(int size) : lu(size) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};

DenseLu& content(SUNLinearSolver solver) { return *static_cast<DenseLu*>(solver->content); }

Eigen::Map<Eigen::MatrixXd> matrix_of(SUNMatrix A) {
  return {SUNDenseMatrix_Data(A), SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A)};  // column-major, as Eigen's
}

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }

// A zero pivot is a recoverable failure, as in SUNLinSol_Dense: CVODE retries with a smaller step.
int setup(SUNLinearSolver solver, SUNMatrix A) {
  DenseLu& dense = content(solver);
  dense.lu.compute(matrix_of(A));
  return (dense.lu.matrixLU().diagonal().array() == 0.0).any() ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

// P A = L U: x = P b, then L y = x and U x = y by columns, in place (Eigen's blocked triangular solves cost ten times
// as much for the 18 x 18 systems of a 4-DOF arm). Each column's update runs down contiguous memory (ivdep: x is not
// in the factor).
int solve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  const Eigen::PartialPivLU<Eigen::MatrixXd>& lu = content(solver).lu;
  const Eigen::MatrixXd& LU = lu.matrixLU();
  const Eigen::Index n = LU.rows();
  Eigen::Map<Eigen::VectorXd> y = as_eigen(x);
  y = lu.permutationP() * as_eigen(b);  // Eigen permutes in place when x is b
  double* yd = y.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* column = LU.col(j).data();
    const double y_j = yd[j];
#pragma GCC ivdep
    for (Eigen::Index i = j + 1; i < n; ++i) yd[i] -= column[i] * y_j;
  }
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    const double* column = LU.col(j).data();
    yd[j] /= column[j];
    const double y_j = yd[j];
#pragma GCC ivdep
    for (Eigen::Index i = 0; i < j; ++i) yd[i] -= column[i] * y_j;
  }
  return SUNLS_SUCCESS;
}

int release(SUNLinearSolver solver) {
  delete static_cast<DenseLu*>(solver->content);
  solver->content = nullptr;
  SUNLinSolFreeEmpty(solver);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_dense_lu_solver(SUNContext context, int size) {
  SUNLinearSolver solver = SUNLinSolNewEmpty(context);
  if (!solver) throw std::bad_alloc();
  solver->content = new DenseLu(size);
  solver->ops->gettype = type;
  solver->ops->getid = id;
  solver->ops->initialize = initialize;
  solver->ops->setup = setup;
  solver->ops->solve = solve;
  solver->ops->free = release;
  return solver;
}

}  // namespace nnm
