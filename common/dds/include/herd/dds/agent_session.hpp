// What every agent process does around its law: get the scenario, say hello, answer each
// observation with a command, and leave when the world announces the end.
#pragma once

#include "herd/dds/node.hpp"
#include "herd/scenario.hpp"

#include "herdPubSubTypes.h"

#include <atomic>
#include <condition_variable>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

namespace herd::dds {

/// Several runs are announced on the domain and the agent was given no --run-id: bad input.
class AmbiguousRun : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class AgentSession {
 public:
  /// Fills `command.velocity` (and, for the sheepdog, phase and waypoint) from `observation`.
  using Answer = std::function<void(const msg::Observation& observation, msg::Command& command)>;

  AgentSession(int domain, int agent_id, NodeOptions options = {});

  /// Serve only the run with this id (herd run passes it with --run-id): announcements of any
  /// other run are ignored. Call before wait_for_scenario.
  void accept_only_run(const std::string& run_id);

  /// Blocks until the world's scenario announcement arrives and builds it. Without
  /// accept_only_run, it listens kRunSettle longer and takes the one run announced (and logs
  /// which). Throws ScenarioError when it does not validate, DdsError on timeout or stop signal,
  /// AmbiguousRun when several runs are announced. `waited_before`: how long the caller has
  /// waited already (an earlier participant), so that the timeout's message names the whole wait.
  const Scenario& wait_for_scenario(std::chrono::milliseconds timeout,
                                    std::chrono::milliseconds waited_before = std::chrono::milliseconds(0));

  /// A session with its scenario (wait_for_scenario done), of the run `run_id` (empty: any).
  /// A participant that has no scenario after `rejoin_after` is replaced by a new one: with a
  /// hundred clients, Fast DDS 2.9.1's discovery server left a few of them unmatched with the
  /// world (or matched on one side only) for good, and a new participant is matched like any other.
  static std::unique_ptr<AgentSession> join(int domain, int agent_id, const NodeOptions& options,
                                            const std::string& run_id, std::chrono::milliseconds timeout,
                                            std::chrono::milliseconds rejoin_after = std::chrono::seconds(10));
  const Scenario& scenario() const { return *scenario_; }

  /// Opens this agent's own observation reader and command writer; `answer` runs on a DDS thread.
  void start(Answer answer);

  /// Says hello until the first observation (again when a new world joins, e.g. one resumed from
  /// its checkpoint), then serves until the world announces the end (0),
  /// a stop signal (0), or the world vanishes (3). Returns the exit status. After the end it
  /// returns once the world has closed the run (its second RUN_ENDED, once every reader
  /// acknowledged the first) or its participant has left, at most kWorldLeaves later. The
  /// process should then end without deleting the participant (herd/dds/end_process.hpp).
  int serve();

  /// Stops answering (no command from now on, not even for an observation being answered) and
  /// makes serve() return soon, as if the world had ended the run: for a law that failed (the
  /// Python SDK's callback raised) and whose process must leave instead of answering on.
  void leave() {
    left_ = true;
    ended_ = true;
  }

  Node& node() { return node_; }
  const std::string& run_id() const { return run_id_; }
  const std::string& name() const { return name_; }

  /// How long an agent without --run-id listens after the first announcement for others: the
  /// worlds announce every second, so one that discovery found a moment later is heard.
  static constexpr std::chrono::milliseconds kRunSettle{1500};

  /// How long an agent waits after the end announcement for the world to close the run: the
  /// world waits up to 3 s for the end's acknowledgments, then announces the end again, and a
  /// world whose second announcement goes unheard is dropped when its lease (1.5 s) runs out.
  static constexpr std::chrono::milliseconds kWorldLeaves{5000};

 private:
  void choose_run(std::chrono::steady_clock::time_point deadline);
  void on_observation(const msg::Observation& obs);
  void note_unsent(std::uint64_t tick);
  void wait_for_world_to_close();

  int agent_id_;
  std::string name_;
  std::mutex mutex_;
  std::condition_variable announced_;  // a hundred agents polling cost a loaded machine its discovery
  std::optional<msg::ScenarioAnnouncement> announcement_;
  std::string wanted_run_;  // empty: the one run announced
  std::set<std::string> announced_runs_;
  int domain_;
  std::string run_id_;
  std::unique_ptr<Scenario> scenario_;
  std::optional<ParticipantPrefix> ending_world_;  // the participant that announced the end
  Answer answer_;
  Reader<msg::ScenarioAnnouncement>* scenario_reader_ = nullptr;
  Writer<msg::Command>* command_writer_ = nullptr;
  Writer<msg::Hello>* hello_writer_ = nullptr;
  Reader<msg::Observation>* observation_reader_ = nullptr;
  msg::Command command_;
  std::atomic<bool> observed_{false};
  // No command before a hello: the world locks this agent's command topic onto the participant
  // that said hello for it (world/command_gate.hpp).
  std::atomic<bool> hello_said_{false};
  std::atomic<bool> ended_{false};
  bool closed_ = false;  // the world's second RUN_ENDED; under mutex_
  std::condition_variable closed_cv_;
  std::atomic<bool> left_{false};  // leave(): answer nothing more
  std::atomic<bool> rehello_{false};  // a new world matched: say hello again
  std::uint64_t seq_ = 0;
  std::uint64_t observations_received_ = 0;
  std::uint64_t observations_lost_ = 0;
  std::uint64_t last_observation_seq_ = 0;
  // Last, so that it dies first: its destructor closes the participant, which no listener
  // outlasts, before any member the callbacks reach dies, also when the constructor throws.
  Node node_;
};

}  // namespace herd::dds
