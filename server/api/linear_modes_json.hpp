#pragma once
// POST /api/linear_modes (docs/api.md): the equilibrium and linear normal modes of a setup, computed at once (a few
// milliseconds: the dashboard's live sliders) and never a job, so never queued, cached or stored.
#include <nlohmann/json.hpp>

#include "engine/model/robot.hpp"

namespace nnm::api {

// body: preset | sigma_deg + q_eq_deg | sigma_deg + theta_deg ("model" may be present: the caller resolved it), read
// and checked as the modes request's (InputError naming the field). The answer: joints, equilibrium {q, theta, V,
// deflection_bound} and linear_modes [{index, omega, frequency_hz, shape, dominant_joint}] as in the modes result, and
// p_WTcp_m (the TCP at the equilibrium in the base frame [m], null for a model without a TCP).
nlohmann::json linear_modes_answer(const nlohmann::json& body, const Robot& robot);

}  // namespace nnm::api
