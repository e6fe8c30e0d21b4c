#include "engine/modes/matrix_exponential.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/common/errors.hpp"

namespace nnm {

namespace {

// Pade coefficients b_0..b_m of degrees 3..9 and 13 (Higham 2005, as Eigen's MatrixExponential.h).
constexpr std::array<double, 4> kPade3 = {120.0, 60.0, 12.0, 1.0};
constexpr std::array<double, 6> kPade5 = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
constexpr std::array<double, 8> kPade7 = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
constexpr std::array<double, 10> kPade9 = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                                           2162160.0,     110880.0,     3960.0,       90.0,        1.0};
constexpr std::array<double, 14> kPade13 = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                                            1187353796428800.0,  129060195264000.0,   10559470521600.0,
                                            670442572800.0,      33522128640.0,       1323241920.0,
                                            40840800.0,          960960.0,            16380.0,
                                            182.0,               1.0};
// The largest 1-norms for degrees 3, 5, 7, 9 (backward error below double's unit roundoff) and 13's scaling target.
constexpr double kTheta3 = 1.495585217958292e-2, kTheta5 = 2.539398330063230e-1, kTheta7 = 9.504178996162932e-1,
                 kTheta9 = 2.097847961257068, kTheta13 = 5.371920351148152;

const double* pade_coefficients(int degree) {
  switch (degree) {
    case 3: return kPade3.data();
    case 5: return kPade5.data();
    case 7: return kPade7.data();
    case 9: return kPade9.data();
    default: throw std::logic_error("MatrixExponential: no Pade degree " + std::to_string(degree));
  }
}

}  // namespace

MatrixExponential::MatrixExponential(int dimension) {
  for (RowMatrix* m : {&even_powers_[0], &even_powers_[1], &even_powers_[2], &even_powers_[3], &scaled_, &U_, &V_,
                       &work_, &denominator_})
    m->resize(dimension, dimension);
}

void MatrixExponential::compute(const RowMatrix& A, RowMatrix& result) {
  // A NaN would slip past the norm's comparisons (and Eigen's exp returns NaNs without a word); the sum of all
  // entries' magnitudes is not finite if one is not (or all overflow together), at a tenth of allFinite's cost.
  if (!std::isfinite(A.cwiseAbs().sum())) throw IntegrationError("matrix exponential: the matrix is not finite");
  const double norm = A.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  if (norm < kTheta3) pade(A, 3);
  else if (norm < kTheta5) pade(A, 5);
  else if (norm < kTheta7) pade(A, 7);
  else if (norm < kTheta9) pade(A, 9);
  else {
    std::frexp(norm / kTheta13, &squarings);
    squarings = std::max(squarings, 0);
    scaled_ = A.unaryExpr([squarings](double x) { return std::ldexp(x, -squarings); });
    pade13(scaled_);
  }
  solve(result);
  for (int i = 0; i < squarings; ++i) {
    multiply(result, result, work_);
    result.swap(work_);
  }
}

// U = A (b_m A^(m-1) + .. + b_3 A^2 + b_1 I), V = b_(m-1) A^(m-1) + .. + b_2 A^2 + b_0 I.
void MatrixExponential::pade(const RowMatrix& A, int degree) {
  const double* b = pade_coefficients(degree);
  const int half = (degree - 1) / 2;
  multiply(A, A, even_powers_[0]);
  for (int j = 1; j < half; ++j) multiply(even_powers_[j - 1], even_powers_[0], even_powers_[j]);
  work_ = b[2 * half + 1] * even_powers_[half - 1];
  V_ = b[2 * half] * even_powers_[half - 1];
  for (int j = half - 1; j >= 1; --j) {
    work_ += b[2 * j + 1] * even_powers_[j - 1];
    V_ += b[2 * j] * even_powers_[j - 1];
  }
  work_.diagonal().array() += b[1];
  V_.diagonal().array() += b[0];
  multiply(A, work_, U_);
}

// U = A (A^6 (b_13 A^6 + b_11 A^4 + b_9 A^2) + b_7 A^6 + b_5 A^4 + b_3 A^2 + b_1 I), V likewise with the even b's.
void MatrixExponential::pade13(const RowMatrix& A) {
  const auto& b = kPade13;
  RowMatrix &A2 = even_powers_[0], &A4 = even_powers_[1], &A6 = even_powers_[2], &inner = even_powers_[3];
  multiply(A, A, A2);
  multiply(A2, A2, A4);
  multiply(A4, A2, A6);
  inner = b[13] * A6 + b[11] * A4 + b[9] * A2;
  multiply(A6, inner, work_);
  work_ += b[7] * A6 + b[5] * A4 + b[3] * A2;
  work_.diagonal().array() += b[1];
  multiply(A, work_, U_);
  inner = b[12] * A6 + b[10] * A4 + b[8] * A2;
  multiply(A6, inner, V_);
  V_ += b[6] * A6 + b[4] * A4 + b[2] * A2;
  V_.diagonal().array() += b[0];
}

void MatrixExponential::solve(RowMatrix& result) {
  // Gaussian elimination of [V - U | V + U], the row of the largest pivot first, then back substitution.
  const Eigen::Index n = U_.rows();
  denominator_ = V_ - U_;
  result = V_ + U_;
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p;
    const double largest = denominator_.col(k).tail(n - k).cwiseAbs().maxCoeff(&p);
    if (!(largest > 0.0)) throw IntegrationError("matrix exponential: the Pade denominator is singular");
    denominator_.row(k).swap(denominator_.row(k + p));
    result.row(k).swap(result.row(k + p));
    const Eigen::Index below = n - k - 1;
    if (below == 0) break;
    for (Eigen::Index i = k + 1; i < n; ++i) {
      const double multiplier = denominator_(i, k) / denominator_(k, k);
      denominator_.row(i).tail(below) -= multiplier * denominator_.row(k).tail(below);
      result.row(i) -= multiplier * result.row(k);
    }
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    const Eigen::Index below = n - k - 1;
    if (below > 0)
      multiply(denominator_.row(k).tail(below), result.bottomRows(below), result.row(k), -1.0, Accumulate::add);
    result.row(k) /= denominator_(k, k);
  }
}

}  // namespace nnm
