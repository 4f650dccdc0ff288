// The world process: announces the scenario, waits for every agent, then ticks: observations
// out (with the sensing rule), commands in, Euler step, measurements, outputs.
#pragma once

#include "inbox.hpp"
#include "run_recorder.hpp"

#include "herd/dds/node.hpp"
#include "herd/metrics.hpp"
#include "herd/scenario.hpp"
#include "herd/world_model.hpp"

#include "herdPubSubTypes.h"

#include <memory>
#include <string>
#include <vector>

namespace herd::world {

struct WorldOptions {
  std::string out_dir;             ///< run directory
  int domain = 0;
  TimeMode mode = TimeMode::Lockstep;
  double startup_timeout_s = 30.0; ///< how long to wait for every agent's hello
};

class WorldApp {
 public:
  WorldApp(Scenario scenario, std::string scenario_text, WorldOptions options);
  /// Runs to the end; returns the exit status (0 goal, 1 not reached/stalled, 3 runtime failure).
  int run();

 private:
  struct TickOutcome {
    Phase phase = Phase::Positioning;
    std::size_t waypoint = 1;
  };
  void announce();
  bool wait_for_agents();
  void publish_observations();
  TickOutcome collect_lockstep();
  TickOutcome collect_realtime();
  void apply(int id, const Inbox::Arrival& arrival);
  void note_dog(const msg::Command& c);
  void report_progress(bool force);
  int finish(const std::string& reason, int exit_code, bool reached);

  Scenario scenario_;
  std::string scenario_text_;
  WorldOptions options_;
  std::string run_id_;
  int agents_;  // sheep + sheepdog; agent id k is index k (0 = sheepdog)
  dds::Node node_;
  Inbox inbox_;
  dds::Writer<msg::ScenarioAnnouncement>* scenario_writer_ = nullptr;
  dds::Writer<msg::RunControl>* control_writer_ = nullptr;
  std::vector<dds::Writer<msg::Observation>*> observation_writers_;
  WorldModel world_;
  RunMetrics metrics_;
  RunRecorder recorder_;
  msg::Observation observation_;
  std::uint64_t seq_ = 0;

  Phase phase_ = Phase::Positioning;
  std::size_t waypoint_ = 1;
  std::vector<std::uint64_t> missed_;     // per agent: no command by the deadline
  std::vector<std::uint64_t> rejected_;   // per agent: command not finite
  std::vector<bool> in_contact_;
  std::vector<double> rtt_us_;            // per answered (tick, agent), after warm-up
  std::vector<double> tick_rtt_us_;       // per tick: first observation out -> last command in
  std::vector<double> agent_us_;          // agent processing time (agent clock)
  std::int64_t tick_sent_ns_ = 0;
  std::int64_t started_ns_ = 0;
  std::int64_t last_progress_ns_ = 0;
  std::uint64_t last_progress_tick_ = 0;
};

}  // namespace herd::world
