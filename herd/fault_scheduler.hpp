// The supervisor's side of a fault plan: on the world's simulated clock it kills and restarts
// processes and cuts them off (partitions), and tells the world what it did.
#pragma once

#include "run_participant.hpp"
#include "supervisor.hpp"

#include "herd/dds/node.hpp"
#include "herd/fault_plan.hpp"

#include "herdPubSubTypes.h"

#include <chrono>
#include <optional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace herd::cli {

class FaultScheduler {
 public:
  /// `templates` are the children as first started, by name, to start them again after a crash.
  /// `herd` is herd run's participant, made with its clock followed: the schedule runs on that
  /// clock, and the notices go out on it. It outlives the scheduler.
  /// Faults at or before `start_t` are taken as done: a run resumed from a checkpoint at
  /// start_t had them before it.
  FaultScheduler(const FaultPlan& plan, RunParticipant& herd, std::map<std::string, Child> templates,
                 std::string run_id, double start_t = -1.0);

  /// Acts on every fault whose time has come; returns true while some fault is still ahead.
  bool poll(Supervisor& sup);

  /// Whether the supervisor itself ended `name` (a planned crash), so its death is no failure.
  /// While the world is down by the plan, and for a grace after its restart, an agent that gives
  /// up on it is no failure either: it is started again.
  bool planned_death(const std::string& name) const;

  double clock() const { return herd_.clock(); }

 private:
  struct Action {
    double at;
    std::string process;
    std::string kind;  // crash, restart, partition, heal
    double restart_after = 0.0;  // a crash of the world: wall seconds until it is started again
  };
  void notify(const Action& a);
  Child again(const std::string& name);  // its template, with a log file of its own
  void restart_world(Supervisor& sup);
  void revive_agents(Supervisor& sup);
  using WallClock = std::chrono::steady_clock;

  std::vector<Action> actions_;  // in time order
  std::size_t next_ = 0;
  std::map<std::string, Child> templates_;
  std::map<std::string, int> restarts_;
  std::set<std::string> killed_;
  // The world's clock stops with the world, so its restart runs on the wall clock.
  std::optional<WallClock::time_point> world_restart_at_;
  WallClock::time_point revive_until_{};  // agents that give up on the world are started again
  RunParticipant& herd_;
  dds::Writer<msg::FaultNotice>* notices_ = nullptr;
  const std::string run_id_;
};

}  // namespace herd::cli
