// One tick of the method, written once (herd/tick_engine.hpp).
#include "herd/tick_engine.hpp"

#include "herd/agent_name.hpp"
#include "herd/exit_codes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace herd {

const char* end_reason(RunEnd end) {
  switch (end) {
    case RunEnd::GoalReached: return "goal reached";
    case RunEnd::Stalled: return "the sheepdog stalled";
    case RunEnd::MaxTime: return "max_time reached";
    case RunEnd::Blocked: return "the formation cannot be pushed on";
  }
  return "?";
}

int exit_code(RunEnd end) { return end == RunEnd::GoalReached ? kExitGoalReached : kExitNotReached; }

std::uint64_t max_ticks(const SimulationParams& simulation) {
  return static_cast<std::uint64_t>(std::llround(simulation.max_time / simulation.dt));
}

TickEngine::TickEngine(const Scenario& scenario, RunRecorder* recorder)
    : scenario_(scenario),
      recorder_(recorder),
      world_(scenario),
      metrics_(world_),
      max_ticks_(herd::max_ticks(scenario.def.simulation)),
      in_contact_(scenario.formation.ids.size() + 1, false),
      // As the sheepdogs get them (herd::sheepdog_config): a plan of one waypoint is doubled.
      waypoint_count_(std::max<std::size_t>(scenario.plan.waypoints.size(), 2)),
      claims_refused_(scenario.formation.ids.size() + 1, 0) {}

void TickEngine::event(const std::string& text) {
  if (recorder_) recorder_->event(world_.t(), text);
}

void TickEngine::record_row() {
  digest_.add(world_, phase_, waypoint_);
  if (recorder_) recorder_->row(world_, phase_, waypoint_);
}

std::optional<RunEnd> TickEngine::begin_tick() {
  if (world_.tick() < max_ticks_) return std::nullopt;
  record_row();
  return RunEnd::MaxTime;
}

void TickEngine::guidance(Phase phase, std::size_t waypoint) {
  if (phase == Phase::Done) claimed_ = true;
  if (phase == phase_ && waypoint == waypoint_) return;
  if (waypoint != waypoint_)
    event("waypoint " + std::to_string(waypoint_) + " reached, now " + std::to_string(waypoint));
  if (phase != phase_) event(std::string("phase ") + to_string(phase));
  phase_ = phase;
  waypoint_ = waypoint;
}

bool TickEngine::goal_test() const {
  return (world_.c_F() - scenario_.def.goal).norm() < scenario_.def.control.tol_waypoint;
}

void TickEngine::refuse_claim() {
  if (claims_refused_[kSheepdogId]++ > 0) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "refused the sheepdog's claim that the goal is reached at tick %llu: c_F is %.3f m from the "
                "goal (tol_waypoint %.3f m); the run goes on",
                static_cast<unsigned long long>(world_.tick()), (world_.c_F() - scenario_.def.goal).norm(),
                scenario_.def.control.tol_waypoint);
  event(buf);
}

std::optional<RunEnd> TickEngine::close_tick() {
  record_row();
  const bool claimed = std::exchange(claimed_, false);
  if (goal_test()) return RunEnd::GoalReached;
  if (claimed) refuse_claim();
  if (phase_ == Phase::Stalled) return RunEnd::Stalled;
  if (phase_ == Phase::Blocked) return RunEnd::Blocked;
  return std::nullopt;
}

const StepOutcome& TickEngine::advance() {
  last_step_ = world_.step();
  for (std::size_t id = 0; id < in_contact_.size(); ++id) {
    const bool hit = std::find(last_step_.contacts.begin(), last_step_.contacts.end(), int(id)) !=
                     last_step_.contacts.end();
    if (hit && !in_contact_[id]) event("contact: " + agent_name(int(id)) + " blocked");
    in_contact_[id] = hit;
  }
  metrics_.add_contacts(last_step_.contacts);
  metrics_.record(world_);
  return last_step_;
}

void TickEngine::restore_judgement(const std::vector<std::uint64_t>& claims_refused, std::uint64_t digest) {
  if (claims_refused.size() != claims_refused_.size())
    throw std::invalid_argument("claims_refused: " + std::to_string(claims_refused.size()) + " agents for " +
                                std::to_string(claims_refused_.size()));
  claims_refused_ = claims_refused;
  digest_.restore(digest);
}

void TickEngine::restore(Phase phase, std::size_t waypoint, const std::vector<bool>& in_contact) {
  phase_ = phase;
  waypoint_ = waypoint;
  in_contact_ = in_contact;
}

}  // namespace herd
