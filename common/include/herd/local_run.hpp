// The whole method in one process, without DDS: the reference the distributed run must match.
#pragma once

#include "herd/file_io.hpp"
#include "herd/metrics.hpp"
#include "herd/run_recorder.hpp"
#include "herd/sheepdog_controller.hpp"
#include "herd/tick_engine.hpp"
#include "herd/world_model.hpp"

#include <functional>
#include <optional>
#include <string>

namespace herd {

struct LocalRunResult {
  RunEnd end = RunEnd::MaxTime;
  bool reached_goal = false;
  bool stalled = false;
  double sim_time_s = 0.0;
  std::uint64_t ticks = 0;
  std::optional<RunMetrics> metrics;  ///< what the run measured, to its last tick
  std::string state_digest;           ///< summary.json's state_digest
};

/// Called after every tick with the world, the sheepdog's last step and the metrics so far.
using TickObserver =
    std::function<void(const WorldModel&, const SheepdogStep&, const RunMetrics&)>;

/// Sheepdog configuration derived from a scenario (waypoint centres, goal, R_F, gains).
SheepdogConfig sheepdog_config(const Scenario& scenario);

/// Every sheep's position in the formation's id order (what SheepdogStrategy::observe_sheep takes).
std::vector<Vec2> sheep_positions(const WorldModel& world);

/// Called at every tick before the integration, with the state the tick starts from and the
/// sheepdog's step computed from it; also for the last tick (phase Done or Stalled), which is
/// not integrated. What trajectory.csv records.
using TickStart = std::function<void(const WorldModel&, const SheepdogStep&)>;

/// What a caller of run_local can hook in.
struct LocalRunHooks {
  TickObserver observer;
  TickStart on_tick_start;
  RunRecorder* recorder = nullptr;  ///< the run's rows and events: the same bytes as the world's
  std::function<void(const TickEngine&, RunEnd)> at_end;  ///< the state the run ended in, and why
  /// The recorder could not write: the state the run stopped in, and the error; the run ends
  /// there. Without it the WriteError goes on to run_local's caller.
  std::function<void(const TickEngine&, const WriteError&)> at_write_error;
  /// A plan whose `clock: simulated` links the run goes through (herd/sim_network.hpp), as the
  /// world does; null, or a plan without such links: every message arrives at once.
  const FaultPlan* plan = nullptr;
  SimDelivery delivery = SimDelivery::Reliable;
};
/// Runs the scenario in lockstep to the goal, a stall, or max_time, through the tick engine the
/// world uses (herd/tick_engine.hpp).
LocalRunResult run_local(const Scenario& scenario, const LocalRunHooks& hooks = {});

}  // namespace herd
