#pragma once
// Serial N_Vectors seen as Eigen vectors: an owning RAII vector and a view of any serial N_Vector SUNDIALS passes in.
#include <Eigen/Core>
#include <nvector/nvector_serial.h>

namespace nnm {

// The data of a serial N_Vector as an Eigen vector (no copy).
inline Eigen::Map<Eigen::VectorXd> as_eigen(N_Vector v) {
  return {N_VGetArrayPointer_Serial(v), static_cast<Eigen::Index>(N_VGetLength_Serial(v))};
}

// Replaces v's hot operations (and so those of its clones) by ones compiled here, with the same arithmetic.
void use_compiled_vector_ops(N_Vector v);

// An owning serial N_Vector, with use_compiled_vector_ops.
class NVector {
 public:
  NVector(SUNContext context, Eigen::Index size);
  NVector(SUNContext context, const Eigen::Ref<const Eigen::VectorXd>& values);
  ~NVector();
  NVector(const NVector&) = delete;
  NVector& operator=(const NVector&) = delete;
  N_Vector get() const { return vector_; }
  Eigen::Map<Eigen::VectorXd> values() const { return as_eigen(vector_); }

 private:
  N_Vector vector_ = nullptr;
};

}  // namespace nnm
