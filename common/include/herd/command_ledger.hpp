// What the world knows of each agent's commands: who is up, and what was missed, late, rejected
// or never answered. Its state is what a checkpoint keeps of it.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace herd {

/// One agent's record.
struct AgentRecord {
  bool up = true;                ///< false: lost (crash, liveliness, unresponsive); not waited for
  int consecutive_misses = 0;
  std::uint64_t missed = 0, rejected = 0, late = 0;
  std::uint64_t observations_sent = 0;
};

struct LedgerState {
  std::vector<AgentRecord> agents;                     ///< by agent id, 0 = sheepdog
  std::vector<std::pair<std::uint64_t, int>> pending;  ///< missed (tick, agent), not yet arrived
  std::uint64_t lost_commands = 0;                     ///< (tick, agent) pairs never answered
};

class CommandLedger {
 public:
  /// An agent that misses this many ticks in a row is lost before DDS liveliness says so.
  static constexpr int kLostAfterMisses = 25;
  /// A missed (tick, agent) still unanswered this many ticks later is written off as lost.
  static constexpr std::uint64_t kLateHorizonTicks = 500;

  explicit CommandLedger(int agents) { state_.agents.resize(agents); }
  const LedgerState& state() const { return state_; }
  /// Throws std::invalid_argument when the agent count differs.
  void restore(const LedgerState& state);

  const AgentRecord& agent(int id) const { return state_.agents.at(id); }
  int agents() const { return static_cast<int>(state_.agents.size()); }
  /// Who is up: the agents a lockstep tick waits for.
  std::vector<bool> up() const;
  /// The sequence number of the next observation to agent `id`; it counts as sent once DDS took
  /// it (observation_sent), so that a refused write leaves no gap the agent would count as loss.
  std::uint64_t next_observation(int id) const { return state_.agents.at(id).observations_sent + 1; }
  void observation_sent(int id) { ++state_.agents.at(id).observations_sent; }
  /// A command of `id` arrived in time.
  void answered(int id) { state_.agents.at(id).consecutive_misses = 0; }
  void rejected(int id) { ++state_.agents.at(id).rejected; }
  /// No command from `id` for `tick`; true when this miss makes it lost (kLostAfterMisses in a row).
  bool missed(std::uint64_t tick, int id);
  /// The command of a missed (tick, id) came after all.
  void late(std::uint64_t tick, int id);
  /// True when the agent was up (it is now down) / down (it is now up).
  bool mark_down(int id);
  bool mark_up(int id);
  /// The missed (tick, agent) pairs now written off as lost: all of them, or those older than
  /// kLateHorizonTicks at tick `now`.
  std::vector<std::pair<std::uint64_t, int>> settle(std::uint64_t now, bool all);

  std::uint64_t total_missed() const;
  std::uint64_t total_rejected() const;
  std::uint64_t total_late() const;
  std::uint64_t lost_commands() const { return state_.lost_commands; }

 private:
  LedgerState state_;
};

}  // namespace herd
