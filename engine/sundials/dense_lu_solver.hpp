#pragma once
// CVODE(S)'s dense direct linear solver, a partial-pivoting LU: SUNDIALS' own (SUNLinSol_Dense) is compiled
// without optimisation in Debian's libsundials 6.4.1, and its back-substitution was a tenth of a simulation's time.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace nnm {

// A SUNLinearSolver for size x size dense SUNMatrix systems; SUNLinSolFree releases it.
SUNLinearSolver make_dense_lu_solver(SUNContext context, int size);

}  // namespace nnm
