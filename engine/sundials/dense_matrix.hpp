#pragma once
// CVODE(S)'s dense Newton matrix with its hot operations compiled here: Debian's libsundials 6.4.1 is built without
// optimisation (-O0), and its copy and I + c A of an 18 x 18 matrix cost 10 000 instructions each, at every setup.
#include <sundials/sundials_context.h>
#include <sundials/sundials_matrix.h>

namespace nnm {

// A size x size SUNDenseMatrix whose copy, zero, scale-add-identity and clone (so the clones CVODE makes, e.g. of the
// saved Jacobian) are compiled here, with SUNDIALS' own arithmetic in its order; SUNMatDestroy releases it.
SUNMatrix make_dense_matrix(SUNContext context, int size);

}  // namespace nnm
