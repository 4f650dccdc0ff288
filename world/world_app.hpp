// The world process: announces the scenario, waits for every agent, then ticks the shared tick
// engine with the commands that arrive over DDS: observations out (with the sensing rule),
// commands in, Euler step, measurements, outputs.
#pragma once

#include "command_gate.hpp"
#include "inbox.hpp"
#include "latency_book.hpp"
#include "notices.hpp"
#include "run_guard.hpp"
#include "state_publisher.hpp"

#include "herd/checkpoint.hpp"
#include "herd/command_ledger.hpp"
#include "herd/dds/node.hpp"
#include "herd/deadline.hpp"
#include "herd/fault_schedule.hpp"
#include "herd/run_recorder.hpp"
#include "herd/run_summary.hpp"
#include "herd/scenario.hpp"
#include "herd/tick_engine.hpp"

#include "herdPubSubTypes.h"

#include <map>
#include <optional>
#include <set>
#include <utility>
#include <string>
#include <vector>

namespace herd::world {

struct WorldOptions {
  std::string out_dir;             ///< run directory
  int domain = 0;
  TimeMode mode = TimeMode::Lockstep;
  double startup_timeout_s = 30.0; ///< how long to wait for every agent's hello
  dds::NodeOptions node;           ///< QoS set, transport, fault plan
  bool adaptive_deadline = false;  ///< adapt the lockstep deadline also without a fault plan
                                   ///< (loss made outside herd, e.g. by nftables)
  std::string run_id;              ///< this run's id (herd run passes it); empty: a fresh one
  /// Go on from this checkpoint of the run in out_dir (herd-world --resume) instead of tick 0.
  std::optional<Checkpoint> resume;
};

class WorldApp {
 public:
  WorldApp(Scenario scenario, std::string scenario_text, WorldOptions options);
  ~WorldApp() { node_.close(); }  // the world leaves the domain before the rest goes
  /// Runs to the end; returns the exit status (0 goal, 1 not reached/stalled, 3 runtime failure).
  int run();

 private:
  // Startup (world_app.cpp)
  void open_endpoints();
  void announce();
  void announce_state(msg::RunState state, const RunEnding& ending = {});  // herd/control
  bool wait_for_agents();
  int start_ticking();
  int tick_loop();
  // One tick over DDS (world_tick.cpp)
  void publish_observations();
  void fill_observation(int id);  // observation_ for agent `id`, of this tick's state
  // The links in simulated time (world_sim.cpp)
  void collect_simulated();
  std::vector<bool> show_simulated();  // the newest arrived observations out; whom they went to
  void publish_clock();
  void collect_lockstep();
  // Waits up to the deadline for the answers to this tick's observations (`waiting`, by agent
  // id), takes them, counts the misses, the late answers and the commands given up on.
  void settle_arrivals(const std::vector<bool>& waiting);
  void record_miss(int id);
  void collect_realtime();
  void take(int id, const Inbox::Arrival& arrival, const char* status);
  void take_late();
  void reject(int id, const std::string& what);  // commands_rejected, and a line in events.log
  void settle_pending(bool all);
  // Agents and faults between ticks (world_agents.cpp)
  void handle_notices();
  void note_fault(const msg::FaultNotice& f);
  void report_foreign(bool all);  // foreign command writers into events.log (command_gate.hpp)
  void report_hellos();  // refused and unknown hellos into events.log, once each
  void report_wrong_ticks();  // an agent's first command tagged with a tick not observed yet
  std::uint64_t wrong_ticks() const;
  void mark_down(int id, const std::string& why);
  void mark_up(int id, const std::string& why);
  void report_progress(bool force);
  int leave_for(const std::string& rival);  // another run's world is on this domain: exit 3
  // Crashes and partitions at their planned ticks (world_plan.cpp)
  void apply_schedule();
  bool await_restart(int id);  // the restarted agent said hello and its observations reach it
  bool planned_down(int id) const { return !planned_down_.empty() && planned_down_[id]; }
  /// summary.json's "deterministic": whether two runs of this plan give the same bytes, and why.
  nlohmann::json determinism() const;
  // Checkpoints (world_checkpoint.cpp)
  void write_checkpoint();         // RUN_DIR/checkpoint.json for the tick about to run
  void restore(const Checkpoint& c);
  void note_resume(const Checkpoint& c);  // the gap, in events.log
  // The end (world_summary.cpp)
  int finish(const RunEnding& ending);
  int finish_failed(const std::string& reason);
  void announce_end(const RunEnding& ending);
  void close_run(const RunEnding& ending);  // the end announced again, once acknowledged
  nlohmann::json summary(const RunEnding& ending) const;
  nlohmann::json transport_summary() const;
  nlohmann::json commands_summary() const;
  nlohmann::json link_summary() const;
  nlohmann::json agents_summary() const;
  nlohmann::json checkpoint_summary() const;
  RunTimes times() const;

  /// Counts a write DDS refused (it was never sent, so it is no network loss) and says so once
  /// per kind of sample; returns `ok`.
  template <class T>
  bool sent(bool ok, const dds::Writer<T>& writer, const std::string& what) {
    if (!ok && refused_writes_[what]++ == 0) note_refused(what, writer.last_failure());
    return ok;
  }
  void note_refused(const std::string& what, const std::string& why);

  const WorldModel& world() const { return engine_.world(); }
  /// The plan needs the fault transport on the wire (herd/sim_network.hpp).
  bool wire_faults() const { return options_.node.faults && has_wire_faults(*options_.node.faults); }
  double t() const { return engine_.world().t(); }
  std::uint64_t tick() const { return engine_.world().tick(); }

  Scenario scenario_;
  std::string scenario_text_;
  WorldOptions options_;
  std::string run_id_;
  int agents_;  // sheep + sheepdog; agent id k is index k (0 = sheepdog)
  // What the DDS callbacks reach (open_endpoints) is declared before node_, so that it outlives
  // the participant also when the constructor throws (a resume that fails): members die in
  // reverse order, and node_'s destructor closes it, which no listener outlasts.
  Inbox inbox_;
  CommandGate gate_;
  Notices notices_;
  dds::Node node_;
  RunGuard guard_;  // its reader's callback owns what it writes
  Notices::Batch told_;  // taken from notices_, not yet handled
  struct Writers {
    dds::Writer<msg::ScenarioAnnouncement>* scenario = nullptr;
    dds::Writer<msg::RunControl>* control = nullptr;
    dds::Writer<msg::Clock>* clock = nullptr;
    std::vector<dds::Writer<msg::Observation>*> observation;  // by agent id
    std::vector<dds::Reader<msg::Command>*> command;          // by agent id
  } writers_;
  RunRecorder recorder_;
  TickEngine engine_;
  CommandLedger ledger_;
  LatencyBook latency_;
  AdaptiveDeadline deadline_;
  StatePublisher state_;  // herd/state for observers
  std::vector<FaultWindow> windows_;
  std::optional<FaultSchedule> schedule_;           // lockstep with crashes or partitions of agents
  std::vector<bool> planned_down_, planned_hello_;  // by agent id
  std::map<std::string, std::uint64_t> refused_writes_;  // by kind of sample
  std::set<std::pair<int, unsigned>> refused_hellos_;  // (agent, version) reported
  std::set<int> unknown_hellos_;                       // agent ids reported
  msg::Observation observation_;
  std::vector<DelayLine<msg::Observation>> sim_observations_;  // by agent id, in simulated time
  std::vector<std::uint64_t> shown_state_tick_;                // of the observation each was sent last

  // Checkpoints (herd/checkpoint.hpp): every so many ticks, and what earlier worlds of this run
  // spent before this one went on from one.
  struct Resumed {
    std::uint64_t at_tick = 0;     // the tick this world started from
    int resumes = 0;
    double wall_before_s = 0.0, ticking_before_s = 0.0;
    std::optional<double> startup_first_s;
  } resumed_;
  std::uint64_t scenario_hash_ = 0;
  std::uint64_t checkpoint_every_ = 1;
  std::vector<double> checkpoint_us_;  // time to write each checkpoint

  struct Wall {
    std::int64_t started_ns = 0;
    std::int64_t ticking_ns = 0;   // when tick 0 began: the real-time factor leaves discovery out
    std::int64_t tick_sent_ns = 0;
    std::int64_t last_progress_ns = 0, last_announce_ns = 0;
    std::uint64_t last_progress_tick = 0;
  } wall_;
};

}  // namespace herd::world
