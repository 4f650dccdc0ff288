// The part of summary.json every run has, whoever ran it: the world process or --in-process.
#pragma once

#include "herd/tick_engine.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace herd {

/// How a run ended, as summary.json says it.
struct RunEnding {
  std::string reason;      ///< end_reason
  int exit_code = 0;
  bool reached_goal = false;
};
RunEnding ending_of(RunEnd end);

/// The times a run took on the wall clock.
struct RunTimes {
  double wall_s = 0.0;     ///< the whole run, startup included
  double startup_s = 0.0;  ///< until tick 0
  double ticking_s = 0.0;  ///< from tick 0: the real-time factor leaves startup out
};

/// The figures of the state alone (times, distances, distortion, contacts, clearance).
nlohmann::json outcome_figures(const Scenario& scenario, const WorldModel& world, const RunMetrics& metrics);

/// scenario, reached_goal, end_reason, exit_code, mode, wall_time_s, startup_s,
/// real_time_factor and the outcome figures.
nlohmann::json run_summary(const Scenario& scenario, const TickEngine& engine, const RunEnding& ending,
                           const std::string& mode, const RunTimes& times);

}  // namespace herd
