#pragma once
// What the libFuzzer targets share: the David-like arm loaded once, and the line between an answer to bad input and a
// finding, for the CLI and for the server.
#include <exception>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/model/robot.hpp"
#include "server/api/errors_json.hpp"

namespace nnm::fuzz {

// meshes/david_arm/david_arm.json of the source tree, loaded at the first call.
const Robot& david_arm();

// Runs one input as the CLI does: InputError is the expected answer to bad input (its message goes to stderr as it is).
// Any other exception propagates: libFuzzer reports it.
template <class Input>
void expecting_input_errors(Input&& run_input) {
  try {
    run_input();
  } catch (const InputError&) {
  }
}

// Runs one input as the server does: InputError and api::ApiException become the JSON error body, which must
// serialise. Any other exception propagates.
template <class Input>
void expecting_api_errors(Input&& run_input) {
  try {
    run_input();
  } catch (const InputError& e) {
    api::error_body(api::api_error_from_input(e)).dump();
  } catch (const api::ApiException& e) {
    api::error_body(e.error()).dump();
  }
}

}  // namespace nnm::fuzz
