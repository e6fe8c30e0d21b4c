#include "engine/sundials/dense_matrix.hpp"

#include <new>
#include <sunmatrix/sunmatrix_dense.h>

namespace nnm {
namespace {

void use_compiled_matrix_ops(SUNMatrix A);

// The checks of SUNDIALS' own operations (the matrix kinds and sizes) hold by construction: CVODE pairs its Newton
// matrix only with its own clones.
int copy(SUNMatrix A, SUNMatrix B) {
  const realtype* a = SM_DATA_D(A);
  realtype* b = SM_DATA_D(B);
  for (sunindextype k = 0; k < SM_LDATA_D(A); ++k) b[k] = a[k];
  return SUNMAT_SUCCESS;
}

int zero(SUNMatrix A) {
  realtype* a = SM_DATA_D(A);
  for (sunindextype k = 0; k < SM_LDATA_D(A); ++k) a[k] = 0.0;
  return SUNMAT_SUCCESS;
}

// A = c A + I: each entry scaled, then the diagonal's incremented, as SUNMatScaleAddI_Dense does.
int scale_add_identity(realtype c, SUNMatrix A) {
  realtype* a = SM_DATA_D(A);
  for (sunindextype k = 0; k < SM_LDATA_D(A); ++k) a[k] *= c;
  for (sunindextype j = 0; j < SM_COLUMNS_D(A); ++j) SM_ELEMENT_D(A, j, j) += 1.0;
  return SUNMAT_SUCCESS;
}

SUNMatrix clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  if (B) use_compiled_matrix_ops(B);
  return B;
}

void use_compiled_matrix_ops(SUNMatrix A) {
  A->ops->copy = copy;
  A->ops->zero = zero;
  A->ops->scaleaddi = scale_add_identity;
  A->ops->clone = clone;
}

}  // namespace

SUNMatrix make_dense_matrix(SUNContext context, int size) {
  SUNMatrix A = SUNDenseMatrix(size, size, context);
  if (!A) throw std::bad_alloc();
  use_compiled_matrix_ops(A);
  return A;
}

}  // namespace nnm
