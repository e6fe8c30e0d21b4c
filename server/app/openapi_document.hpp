#pragma once
// docs/openapi.json as built into nnm (server/CMakeLists.txt embeds it), served at GET /api/openapi.json.
#include <string_view>

namespace nnm::app {

std::string_view openapi_document();

}  // namespace nnm::app
