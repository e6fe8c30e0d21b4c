#pragma once
// Every answer the server tests receive, written as JSON lines for the API contract test (tests/schema/
// api_contract_test.mjs validates them against docs/openapi.json and docs/ws.schema.json). On only where the
// environment names a directory in NNM_API_ANSWERS; one file per test process.
#include <string>

namespace nnm::test {

struct HttpAnswer;

void log_http_answer(const std::string& method, const std::string& target, const HttpAnswer& answer);
// A WebSocket message as received: text (JSON) or a binary pose frame (its header fields and size are logged).
void log_ws_message(bool binary, const std::string& data);

}  // namespace nnm::test
