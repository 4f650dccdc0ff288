// The whole method in one process, without DDS: the reference the distributed run must match.
#pragma once

#include "herd/metrics.hpp"
#include "herd/sheepdog_controller.hpp"
#include "herd/world_model.hpp"

#include <functional>

namespace herd {

struct LocalRunResult {
  bool reached_goal = false;
  bool stalled = false;
  double sim_time_s = 0.0;
  std::uint64_t ticks = 0;
};

/// Called after every tick with the world, the sheepdog's last step and the metrics so far.
using TickObserver =
    std::function<void(const WorldModel&, const SheepdogStep&, const RunMetrics&)>;

/// Sheepdog configuration derived from a scenario (waypoint centres, goal, R_F, gains).
SheepdogConfig sheepdog_config(const Scenario& scenario);

/// Runs the scenario in lockstep to the goal, a stall, or max_time.
LocalRunResult run_local(const Scenario& scenario, RunMetrics* metrics = nullptr,
                         const TickObserver& observer = {});

}  // namespace herd
