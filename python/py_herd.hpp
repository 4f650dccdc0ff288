// The pieces of the herd Python module, bound in module.cpp: the scenario as a law sees it and
// the agent that joins a run and calls a Python law for each observation.
#pragma once

#include "herd/scenario.hpp"

#include <pybind11/pybind11.h>

#include <memory>

namespace herd::py {

namespace pb = pybind11;

/// Binds Scenario, Map, Control and the planner helpers (astar, waypoints) into `m`.
void bind_scenario(pb::module_& m);

/// Binds Observation, Phase, Agent and join() into `m`.
void bind_agent(pb::module_& m);

/// What a Python law is given about its scenario: one agent's view of it.
struct ScenarioView {
  std::shared_ptr<const Scenario> scenario;
  int id = 0;  ///< the agent's id: a sheep's, or 0 for the sheepdog
};

/// (x, y) as Python sees a point.
inline pb::tuple point(const Vec2& p) { return pb::make_tuple(p.x(), p.y()); }

/// A point from any sequence of two numbers (tuple, list, numpy array). Throws pb::type_error
/// naming `what` for anything else.
Vec2 to_vec2(const pb::handle& value, const char* what);

}  // namespace herd::py
