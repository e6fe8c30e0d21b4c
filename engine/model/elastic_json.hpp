#pragma once
// Model file JSON -> ElasticSpec: {"type": "linear" | "fsj" | "table" | "polynomial" | "none", ...parameters}.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "engine/elastic/elastic.hpp"

namespace nnm {

// Keys: linear k; fsj R, a, x00, x0_max, x_max, sigma_max_deg; table rows: [{sigma_deg, points: [[phi, tau], ...]}];
// polynomial coefficients: [p0, ...], range: [phi_min, phi_max]; none: nothing. SI units (rad, N m).
// Unknown, missing or mistyped keys and non-finite or non-physical values throw InputError whose field is the JSON
// path: field + "." + key, e.g. "elastic.default.R", "elastic.default.rows[1].points[3]".
ElasticSpec parse_elastic_spec(const nlohmann::json& j, const std::string& field);

}  // namespace nnm
