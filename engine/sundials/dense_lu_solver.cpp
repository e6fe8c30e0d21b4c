#include "engine/sundials/dense_lu_solver.hpp"

#include <cmath>
#include <new>
#include <sunmatrix/sunmatrix_dense.h>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/sundials/loop_hints.hpp"
#include "engine/sundials/nvector.hpp"

namespace nnm {
namespace {

// P A = L U is factored in A's own storage, as SUNLinSol_Dense does (CVODE builds A = I - gamma J anew for each setup):
// L unit lower, U upper, column-major; P the row interchanges, row k swapped with row pivot[k].
struct DenseLu {
  explicit DenseLu(int size) : pivot(static_cast<std::size_t>(size)) {}
  std::vector<Eigen::Index> pivot;
};

DenseLu& content(SUNLinearSolver solver) { return *static_cast<DenseLu*>(solver->content); }

Eigen::Map<Eigen::MatrixXd> matrix_of(SUNMatrix A) {
  return {SUNDenseMatrix_Data(A), SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A)};  // column-major, as Eigen's
}

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }

// Right-looking Gaussian elimination with partial pivoting (the first entry of largest magnitude in the column, as
// Eigen's PartialPivLU and LAPACK's getrf choose): for these 18 x 18 systems Eigen's blocked LU cost 22 000
// instructions. The column updates run down contiguous memory (ivdep: one column is read, another written). A zero
// pivot is a recoverable failure, as in SUNLinSol_Dense: CVODE retries with a smaller step.
int setup(SUNLinearSolver solver, SUNMatrix A) {
  DenseLu& dense = content(solver);
  Eigen::Map<Eigen::MatrixXd> lu = matrix_of(A);
  const Eigen::Index n = lu.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i)
      if (std::abs(lu(i, k)) > std::abs(lu(p, k))) p = i;
    dense.pivot[static_cast<std::size_t>(k)] = p;
    if (lu(p, k) == 0.0) return SUNLS_LUFACT_FAIL;
    if (p != k) lu.row(k).swap(lu.row(p));
    double* column_k = lu.col(k).data();
    const double pivot = column_k[k];
    NNM_INDEPENDENT_ITERATIONS
    for (Eigen::Index i = k + 1; i < n; ++i) column_k[i] /= pivot;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      double* column_j = lu.col(j).data();
      const double u_kj = column_j[k];
      NNM_INDEPENDENT_ITERATIONS
      for (Eigen::Index i = k + 1; i < n; ++i) column_j[i] -= column_k[i] * u_kj;
    }
  }
  return SUNLS_SUCCESS;
}

// x = P b, then L y = x and U x = y by columns, in place (Eigen's blocked triangular solves cost ten times as much).
int solve(SUNLinearSolver solver, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  const DenseLu& dense = content(solver);
  const Eigen::Map<Eigen::MatrixXd> lu = matrix_of(A);
  const Eigen::Index n = lu.rows();
  Eigen::Map<Eigen::VectorXd> y = as_eigen(x);
  y = as_eigen(b);
  double* yd = y.data();
  for (Eigen::Index k = 0; k < n; ++k) std::swap(yd[k], yd[dense.pivot[static_cast<std::size_t>(k)]]);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* column = lu.col(j).data();
    const double y_j = yd[j];
    NNM_INDEPENDENT_ITERATIONS
    for (Eigen::Index i = j + 1; i < n; ++i) yd[i] -= column[i] * y_j;
  }
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    const double* column = lu.col(j).data();
    yd[j] /= column[j];
    const double y_j = yd[j];
    NNM_INDEPENDENT_ITERATIONS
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
