#pragma once
// The one error type for bad input: it names the offending field (a JSON path, URDF element or CLI option).
#include <stdexcept>
#include <string>

namespace nnm {

class InputError : public std::runtime_error {
 public:
  InputError(std::string field, const std::string& reason)
      : std::runtime_error(field + ": " + reason), field_(std::move(field)), reason_(reason) {}
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

}  // namespace nnm
