#pragma once
// JSON text to a document, refusing an object that names a key twice: nlohmann keeps the last one silently, so
// {"duration": 1e9, "duration": 1} would run with 1 and a reader could not tell which value was meant.
#include <nlohmann/json.hpp>
#include <string_view>

namespace nnm {

// The document of `text`; nlohmann::json::parse_error (or out_of_range) when it is not JSON, and
// InputError(path of the key, "appears twice ...") for a repeated key, path as json_fields writes it (a.b[2].c).
nlohmann::json parse_json_unique_keys(std::string_view text);

}  // namespace nnm
