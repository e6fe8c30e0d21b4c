// The hot serial N_Vector operations, compiled with the project's optimisation: Debian's libsundials 6.4.1 is built
// without it (-O0), which made its vector kernels a fifth of a simulation's time. Each kernel does the arithmetic of
// SUNDIALS' own serial kernel in the same order (same rounding), including the fallbacks of the fused operations, so
// results do not change. SUNDIALS passes z identical to x or y (in place) but never overlapping them otherwise, so the
// element-wise loops carry no dependence (ivdep) and vectorise (engine/CMakeLists.txt compiles this file with the
// dynamic cost model: at -O2 GCC vectorises no loop that needs a remainder, and states have 4n + 2 entries).
#include <algorithm>
#include <cmath>

#include "engine/common/loop_hints.hpp"
#include "engine/sundials/nvector.hpp"

namespace nnm {
namespace {

struct Span {
  double* data;
  sunindextype size;
};
Span span(N_Vector v) { return {NV_DATA_S(v), NV_LENGTH_S(v)}; }  // the macros, not calls into the -O0 library

// N_VLinearSum_Serial's cases reduce to these three up to exact identities (1 x = x, y + (-x) = y - x).
void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = span(x).data;
  const double* yd = span(y).data;
  auto [zd, n] = span(z);
  if (a == b) {
    NNM_INDEPENDENT_ITERATIONS
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    NNM_INDEPENDENT_ITERATIONS
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    NNM_INDEPENDENT_ITERATIONS
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void constant(realtype c, N_Vector z) {
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = span(x).data;
  const double* yd = span(y).data;
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = span(x).data;
  const double* yd = span(y).data;
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = span(x).data;
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const double* xd = span(x).data;
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const double* xd = span(x).data;
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, realtype b, N_Vector z) {
  const double* xd = span(x).data;
  auto [zd, n] = span(z);
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

realtype weighted_square_sum(N_Vector x, N_Vector w) {
  const double* wd = span(w).data;
  const auto [xd, n] = span(x);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double product = xd[i] * wd[i];
    sum += product * product;
  }
  return sum;
}

realtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(span(x).size));
}

realtype max_norm(N_Vector x) {
  const auto [xd, n] = span(x);
  double max = 0.0;
  for (sunindextype i = 0; i < n; ++i) max = std::max(max, std::abs(xd[i]));
  return max;
}

// SUNDIALS' fallback: z = c_0 X_0, then z += c_k X_k in turn (in place, so an X_k that is z reads the partial sum).
int linear_combination(int count, realtype* c, N_Vector* X, N_Vector z) {
  auto [zd, n] = span(z);
  const double* x0 = span(X[0]).data;
  NNM_INDEPENDENT_ITERATIONS
  for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
  for (int k = 1; k < count; ++k) {
    const double* xk = span(X[k]).data;
    NNM_INDEPENDENT_ITERATIONS
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[k] * xk[i];
  }
  return 0;
}

// SUNDIALS' fallback: Z_k = a_k x + Y_k for each k.
int scale_add_multi(int count, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const auto [xd, n] = span(x);
  for (int k = 0; k < count; ++k) {
    const double* yd = span(Y[k]).data;
    double* zd = span(Z[k]).data;
    NNM_INDEPENDENT_ITERATIONS
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace

void use_compiled_vector_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
}

}  // namespace nnm
