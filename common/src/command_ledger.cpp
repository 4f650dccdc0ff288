// What the world knows of each agent's commands (herd/command_ledger.hpp).
#include "herd/command_ledger.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace herd {

void CommandLedger::restore(const LedgerState& state) {
  if (state.agents.size() != state_.agents.size())
    throw std::invalid_argument(std::to_string(state.agents.size()) + " agents in the checkpoint, " +
                                std::to_string(state_.agents.size()) + " in the scenario");
  state_ = state;
  std::sort(state_.pending.begin(), state_.pending.end());
}

std::vector<bool> CommandLedger::up() const {
  std::vector<bool> up;
  for (const AgentRecord& a : state_.agents) up.push_back(a.up);
  return up;
}

bool CommandLedger::missed(std::uint64_t tick, int id) {
  AgentRecord& a = state_.agents.at(id);
  ++a.missed;
  state_.pending.emplace_back(tick, id);  // ticks only grow: the list stays ordered
  return ++a.consecutive_misses >= kLostAfterMisses;
}

void CommandLedger::late(std::uint64_t tick, int id) {
  ++state_.agents.at(id).late;
  auto& p = state_.pending;
  p.erase(std::remove(p.begin(), p.end(), std::make_pair(tick, id)), p.end());
}

bool CommandLedger::mark_down(int id) {
  AgentRecord& a = state_.agents.at(id);
  if (!a.up) return false;
  a.up = false;
  return true;
}

bool CommandLedger::mark_up(int id) {
  AgentRecord& a = state_.agents.at(id);
  if (a.up) return false;
  a.up = true;
  a.consecutive_misses = 0;
  return true;
}

std::vector<std::pair<std::uint64_t, int>> CommandLedger::settle(std::uint64_t now, bool all) {
  auto& p = state_.pending;
  auto end = all ? p.end() : std::find_if(p.begin(), p.end(), [now](const auto& e) {
    return e.first + kLateHorizonTicks > now;
  });
  std::vector<std::pair<std::uint64_t, int>> lost(p.begin(), end);
  p.erase(p.begin(), end);
  state_.lost_commands += lost.size();
  return lost;
}

std::uint64_t CommandLedger::total_missed() const {
  std::uint64_t n = 0;
  for (const AgentRecord& a : state_.agents) n += a.missed;
  return n;
}

std::uint64_t CommandLedger::total_rejected() const {
  std::uint64_t n = 0;
  for (const AgentRecord& a : state_.agents) n += a.rejected;
  return n;
}

std::uint64_t CommandLedger::total_late() const {
  std::uint64_t n = 0;
  for (const AgentRecord& a : state_.agents) n += a.late;
  return n;
}

}  // namespace herd
