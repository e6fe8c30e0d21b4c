#include <stdexcept>

#include "engine/sundials/context.hpp"
#include "engine/sundials/nvector.hpp"

namespace nnm {

SundialsContext::SundialsContext() {
  if (SUNContext_Create(nullptr, &context_) != 0) throw std::runtime_error("SUNContext_Create failed");
}

SundialsContext::~SundialsContext() { SUNContext_Free(&context_); }

NVector::NVector(SUNContext context, Eigen::Index size) : vector_(N_VNew_Serial(size, context)) {
  if (!vector_) throw std::runtime_error("N_VNew_Serial failed");
  use_compiled_vector_ops(vector_);
  values().setZero();
}

NVector::NVector(SUNContext context, const Eigen::Ref<const Eigen::VectorXd>& values) : NVector(context, values.size()) {
  this->values() = values;
}

NVector::~NVector() { N_VDestroy(vector_); }

}  // namespace nnm
