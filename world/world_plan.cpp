// Crashes and partitions at their planned ticks (herd/fault_schedule.hpp): in lockstep the world
// takes an agent out at the tick its crash or partition is planned for and back at the tick of
// its restart or heal, so the trajectory does not depend on when the signal itself lands; and
// what summary.json says of whether the run repeats.
#include "world_app.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <chrono>
#include <thread>

namespace herd::world {

using Clock = std::chrono::steady_clock;

namespace {
bool crashes_world(const std::optional<FaultPlan>& plan) {
  if (plan)
    for (const CrashFault& c : plan->crashes)
      if (c.process == "world") return true;
  return false;
}
}  // namespace

void WorldApp::apply_schedule() {
  if (!schedule_) return;
  for (const PlannedChange& c : schedule_->at(tick())) {
    if (!c.up) {
      planned_down_[c.agent] = true;
      planned_hello_[c.agent] = false;
      mark_down(c.agent, c.why);
      continue;
    }
    planned_down_[c.agent] = false;
    if (c.restart && !await_restart(c.agent)) continue;  // a hello later takes it back, unplanned
    mark_up(c.agent, c.why);
  }
}

// The supervisor starts the process on this tick's clock; the world holds the tick until the new
// process said hello and the world's observation writer reaches it, publishing its clock again
// meanwhile (the supervisor follows it).
bool WorldApp::await_restart(int id) {
  const auto give_up = Clock::now() + std::chrono::milliseconds(long(options_.startup_timeout_s * 1000));
  planned_down_[id] = true;  // its hello is stashed, not taken as an unplanned return
  while (!stop_requested() && Clock::now() < give_up) {
    handle_notices();
    const auto owner = gate_.owner(id);
    // Both ways: an old participant that leaves after this must not leave the topic unmatched.
    if (planned_hello_[id] && owner && writers_.observation[id]->matched().matched_with(*owner) &&
        writers_.command[id]->matched().matched_with(*owner)) {
      planned_down_[id] = false;
      return true;
    }
    publish_clock();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  planned_down_[id] = false;
  recorder_.event(t(), "planned restart: no hello from " + agent_name(id) + " within " +
                           std::to_string(options_.startup_timeout_s) + " s; going on without it");
  spdlog::warn("t={:.2f} planned restart: no hello from {}", t(), agent_name(id));
  return false;
}

nlohmann::json WorldApp::determinism() const {
  std::string why;
  const bool best_effort = sim_delivery(options_.node.qos) == SimDelivery::BestEffort;
  if (options_.mode == TimeMode::Realtime)
    why = "realtime mode: what arrives by each tick depends on the machine";
  else if (options_.node.faults && has_wall_links(*options_.node.faults) && best_effort)
    why = "best effort on the wire: whether a command makes its deadline depends on the machine";
  else if (scenario_.def.simulation.deadline_ms && wire_faults())
    why = "simulation.deadline_ms under faults on the wire: a repair may come after it";
  else if (options_.adaptive_deadline)
    why = "--adaptive-deadline: the deadline follows the machine's round trips";
  else if (engine_.simulated() && (crashes_world(options_.node.faults) || options_.resume || resumed_.resumes > 0))
    why = "resumed from a checkpoint under links in simulated time: the messages in flight are not in it";
  return {{"by_construction", why.empty()}, {"why", why.empty() ? "lockstep, and every message that counts arrives" : why}};
}

}  // namespace herd::world
