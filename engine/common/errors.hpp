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
  // what() as a string: a NUL inside a name the user sent (a preset, a key) would end what()'s C string there.
  std::string message() const { return field_ + ": " + reason_; }

 private:
  std::string field_;
  std::string reason_;
};

// An integration that failed (CVODES' error, a step size below rounding, too many steps) or was interrupted.
class IntegrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller's cancel flag or interrupt predicate held inside an integration: the caller asked to stop.
class IntegrationInterrupted : public IntegrationError {
 public:
  IntegrationInterrupted() : IntegrationError("interrupted") {}
};

}  // namespace nnm
