#pragma once
// RAII SUNContext: one per thread (SUNDIALS objects of one context must not be used from two threads at once).
#include <sundials/sundials_context.h>

namespace nnm {

class SundialsContext {
 public:
  SundialsContext();
  ~SundialsContext();
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  SUNContext get() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

}  // namespace nnm
