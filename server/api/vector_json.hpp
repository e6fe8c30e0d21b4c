#pragma once
// An Eigen vector as a JSON array of numbers, each times scale (e.g. kDegPerRad).
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace nnm::api {

inline nlohmann::json vector_json(const Eigen::VectorXd& v, double scale = 1.0) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(scale * v[i]);
  return out;
}

}  // namespace nnm::api
