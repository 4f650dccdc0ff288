// The sheepdog's plan as JSON (what `herd plan` prints and plan.json holds).
#pragma once

#include "herd/scenario.hpp"

#include <nlohmann/json.hpp>

namespace herd {

/// R_F, eps, path (cell centres), path_length_m, waypoints, plus the arena, obstacles, start and
/// goal so that a plot needs nothing else.
nlohmann::json plan_json(const Scenario& scenario);

nlohmann::json to_json(const Vec2& p);

}  // namespace herd
