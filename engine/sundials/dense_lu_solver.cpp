#include "engine/sundials/dense_lu_solver.hpp"

#include <new>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>

#include "engine/common/dense_lu.hpp"
#include "engine/sundials/nvector.hpp"

namespace nnm {
namespace {

// P A = L U in A's own storage, as SUNLinSol_Dense does (CVODE builds A = I - gamma J anew for each setup).
DenseLu& content(SUNLinearSolver solver) { return *static_cast<DenseLu*>(solver->content); }

Eigen::Map<Eigen::MatrixXd> matrix_of(SUNMatrix A) {
  return {SUNDenseMatrix_Data(A), SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A)};  // column-major, as Eigen's
}

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }

// A zero pivot is a recoverable failure, as in SUNLinSol_Dense: CVODE retries with a smaller step.
int setup(SUNLinearSolver solver, SUNMatrix A) {
  return content(solver).factorize(matrix_of(A)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

int solve(SUNLinearSolver solver, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  Eigen::Map<Eigen::VectorXd> y = as_eigen(x);
  y = as_eigen(b);
  content(solver).solve(matrix_of(A), y);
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
