// One tick of the method, written once: the commands and guidance in force, the row of the state
// the tick starts from, the end test, the Euler step and what it measures. The world process and
// herd run --in-process both drive it, so both write the same bytes.
#pragma once

#include "herd/metrics.hpp"
#include "herd/run_recorder.hpp"
#include "herd/scenario.hpp"
#include "herd/sim_network.hpp"
#include "herd/sheepdog_controller.hpp"
#include "herd/state_digest.hpp"
#include "herd/world_model.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace herd {

/// How a run can end by the method itself (a process may also end it: a signal, a failure).
enum class RunEnd { GoalReached, Stalled, MaxTime, Blocked };
/// "goal reached", "the sheepdog stalled", "max_time reached", "the formation cannot be pushed on":
/// summary.json's end_reason.
const char* end_reason(RunEnd end);
/// 0 for the goal, 1 otherwise.
int exit_code(RunEnd end);

/// The tick at which max_time is reached: the run's last row, never integrated.
std::uint64_t max_ticks(const SimulationParams& simulation);

/// An agent's answer as it travels back to the world in simulated time.
struct SimCommand {
  Vec2 v = Vec2::Zero();
  Phase phase = Phase::Positioning;  ///< the sheepdog's guidance; unused for a sheep
  std::size_t waypoint = 1;
  std::uint64_t state_tick = 0;      ///< the tick of the state the observation described
};

class TickEngine {
 public:
  /// `recorder` receives the rows and events; null: nothing is written (tests, references).
  TickEngine(const Scenario& scenario, RunRecorder* recorder);

  /// At the start of a tick: at max_time, writes the last row and says so. Call once per tick.
  std::optional<RunEnd> begin_tick();
  /// Agent `id`'s velocity from this tick on; false (and the previous velocity stays) when it is
  /// not finite.
  bool command(int id, const Vec2& v) { return world_.set_command(id, v); }
  /// The sheepdog's phase and waypoint for this tick, from its own step or from its command; a
  /// change goes into events.log.
  void guidance(Phase phase, std::size_t waypoint);
  /// Every command of the tick is in: writes the row of the state the tick starts from and says
  /// whether the run ends here; that tick is not integrated. The world judges: the goal is reached
  /// when its own c_F passes the goal test, whatever the sheepdog says; a DONE it does not confirm
  /// is refused (counted, and written to events.log the first time) and the run goes on; a
  /// sheepdog that gives up (STALLED, BLOCKED) ends the run as not reached.
  std::optional<RunEnd> close_tick();
  /// The goal test on the world's own state: ||c_F - goal|| < tol_waypoint.
  bool goal_test() const;
  /// Whether a sheepdog's waypoint index is one of the scenario's (0 .. waypoint_count() - 1).
  bool valid_waypoint(std::size_t waypoint) const { return waypoint < waypoint_count_; }
  std::size_t waypoint_count() const { return waypoint_count_; }
  /// DONE claims of agent `id` the world's goal test did not confirm.
  std::uint64_t claims_refused(int id) const { return claims_refused_.at(static_cast<std::size_t>(id)); }
  /// Every row's full-precision state so far (summary.json's state_digest).
  const StateDigest& state_digest() const { return digest_; }
  /// The Euler step from the state the tick started from; contacts into events.log and metrics.
  const StepOutcome& advance();

  /// From now on the links between the world and the agents go through the network in simulated
  /// time (herd/sim_network.hpp) of the plan's rules with `clock: simulated`.
  void simulate(const FaultPlan& plan, SimDelivery delivery);
  bool simulated() const { return sim_ != nullptr; }
  /// Simulated: the tick an observation of this tick's state reaches agent `id`; nullopt: lost.
  std::optional<std::uint64_t> observation_arrival(int id);
  /// Simulated: agent `id` answers at this tick; its command sets off back to the world.
  void answer(int id, const SimCommand& command);
  /// Simulated: every agent marked in `up` moves with the newest of its commands arrived by this
  /// tick (the sheepdog's guidance with it); with none new, the miss policy holds or zeroes its
  /// velocity. The ages go into ages.csv. Returns the agents whose command was not finite.
  std::vector<int> apply_arrived(const std::vector<bool>& up);
  /// Simulated: summary.json's "simulated_network" (delivery, age percentiles); null otherwise.
  nlohmann::json sim_summary() const;

  /// After a checkpoint: the guidance and which agents were in contact (world and metrics are
  /// restored through their own accessors).
  void restore(Phase phase, std::size_t waypoint, const std::vector<bool>& in_contact);
  /// After a checkpoint: the refused claims and the digest of the rows before it.
  void restore_judgement(const std::vector<std::uint64_t>& claims_refused, std::uint64_t digest);
  const std::vector<std::uint64_t>& claims_refused() const { return claims_refused_; }

  WorldModel& world() { return world_; }
  const WorldModel& world() const { return world_; }
  RunMetrics& metrics() { return metrics_; }
  const RunMetrics& metrics() const { return metrics_; }
  Phase phase() const { return phase_; }
  std::size_t waypoint() const { return waypoint_; }
  const std::vector<bool>& in_contact() const { return in_contact_; }
  std::uint64_t max_ticks() const { return max_ticks_; }

 private:
  void event(const std::string& text);
  void record_row();
  void refuse_claim();
  void record_ages(int id);
  struct Sim;

  const Scenario& scenario_;
  RunRecorder* recorder_;
  WorldModel world_;
  RunMetrics metrics_;
  std::uint64_t max_ticks_;
  Phase phase_ = Phase::Positioning;
  std::size_t waypoint_ = 1;
  std::vector<bool> in_contact_;
  std::size_t waypoint_count_;
  bool claimed_ = false;                     // a DONE arrived with this tick's guidance
  std::vector<std::uint64_t> claims_refused_;  // by agent id
  StateDigest digest_;
  StepOutcome last_step_;
  std::shared_ptr<Sim> sim_;  // null: the links are the process boundary itself
};

}  // namespace herd
