#pragma once
// Model file JSON -> ElasticSpec: {"type": "linear" | "fsj" | "table" | "polynomial" | "none", ...parameters}.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "engine/elastic/elastic.hpp"

namespace nnm {

// Keys: linear k; fsj R, a, x00, x0_max, x_max, sigma_max_deg; table rows: [{sigma_deg, points: [[phi, tau], ...]}];
// polynomial coefficients: [p0, ...], range: [phi_min, phi_max]; none: nothing. SI units (rad, N m).
// Unknown, missing or mistyped keys and non-finite or non-physical values throw InputError whose field is the JSON
// path: field + "." + key, e.g. "elastic.default.R", "elastic.default.rows[1].points[3]".
ElasticSpec parse_elastic_spec(const nlohmann::json& j, const std::string& field);

// The element of joints[index] from one shared by several joints ("elastic.default"), whose scalar parameters (linear
// k, the six fsj numbers) may each be per joint (engine/model/per_joint.hpp): "k": [1000, 1000, 600] or
// "k": {"joint_1": 1000, "default": 600}; the field then names the entry, e.g. "elastic.default.k[2]".
ElasticSpec parse_elastic_spec_for_joint(const nlohmann::json& j, const std::string& field,
                                         const std::vector<std::string>& joints, int index);

}  // namespace nnm
