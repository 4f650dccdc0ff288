// The files of a run directory: plan.json, trajectory.csv, events.log, summary.json.
#pragma once

#include "herd/file_io.hpp"
#include "herd/metrics.hpp"
#include "herd/sheepdog_controller.hpp"
#include "herd/world_model.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <string>

namespace herd {

class RunRecorder {
 public:
  /// Creates `dir` (and parents), writes plan.json, opens trajectory.csv and events.log.
  /// Every write below throws WriteError (herd/file_io.hpp) naming the file when it fails.
  RunRecorder(const std::string& dir, const Scenario& scenario);
  /// How far trajectory.csv and latency.csv reach, in bytes and rows (for a checkpoint).
  struct Offsets {
    std::uint64_t trajectory_bytes = 0, latency_bytes = 0, rows = 0;
  };
  /// Goes on with the files of a run from a checkpoint: trajectory.csv and latency.csv cut back
  /// to `at` (what was written after it is computed again), events.log and plan.json kept.
  /// Throws ScenarioError naming the file when one is missing or shorter than `at`.
  RunRecorder(const std::string& dir, const Offsets& at);
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// One line of events.log, "t=SECONDS TEXT", written through at once.
  void event(double t, const std::string& text);
  /// One row of trajectory.csv for the world's current state.
  void row(const WorldModel& world, Phase phase, std::size_t waypoint);
  /// One row of latency.csv: tick, agent, rtt_us, agent_us, status (ok, late or lost; a lost
  /// command has no times).
  void latency(std::uint64_t tick, const std::string& agent, double rtt_us, double agent_us,
               const char* status);
  /// One row of ages.csv (runs under a simulated-time plan only; the file is made on the first
  /// row): tick, agent, observation_age_ms (how old the state the agent acted on was when it
  /// acted), command_age_ms (how long ago the agent sent the command in force).
  void age(std::uint64_t tick, const std::string& agent, double observation_ms, double command_ms);
  /// summary.json, written to a temporary file and renamed so it is never half there.
  void summary(const nlohmann::json& summary);
  void flush();
  /// Flushes and closes every file: the last chance to learn that a write failed.
  void close();
  /// Flushes trajectory.csv and latency.csv and returns where they end.
  Offsets offsets();
  /// After a resume: the complete rows cut from trajectory.csv, and the t of the last of them
  /// (the previous world's last tick; < 0 when none was cut).
  std::uint64_t rows_cut() const { return rows_cut_; }
  double cut_until_t() const { return cut_until_t_; }

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  CheckedFile trajectory_, events_, latency_, ages_;
  std::uint64_t rows_ = 0;
  std::uint64_t rows_cut_ = 0;
  double cut_until_t_ = -1.0;
};

}  // namespace herd
