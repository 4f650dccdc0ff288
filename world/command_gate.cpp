// Which writer may command which body: every command must come on its agent's own topic and name
// that agent, and without DDS Security the world also locks each command topic onto the
// participant that said hello for that agent. Everything else is ignored, counted and reported.
#include "command_gate.hpp"

#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <sstream>

namespace herd::world {

namespace {
constexpr std::int64_t kGraceNs = 1'000'000'000;
}

CommandGate::CommandGate(int agents, bool lock) : lock_(lock), owner_(agents), greeted_(agents) {}

void CommandGate::hello(int agent, const Guid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (agent < 0 || agent >= static_cast<int>(owner_.size())) return;
  owner_[agent] = writer.guidPrefix;
  greeted_[agent].insert(writer.guidPrefix);
}

bool CommandGate::admit(int topic_agent, const msg::Command& command, const Guid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool impersonating = command.agent() != topic_agent;
  if (!impersonating && (!lock_ || owner_[topic_agent] == writer.guidPrefix)) return true;
  Foreign& f = foreign_[{topic_agent, writer}];
  if (f.count++ == 0) f.first_ns = now_ns();
  f.impersonating = f.impersonating || impersonating;
  return false;
}

bool CommandGate::excused(int agent, const Guid& writer, const Foreign& f) const {
  return !f.impersonating && greeted_[agent].count(writer.guidPrefix) > 0;
}

std::vector<std::string> CommandGate::take_reports(bool all) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> lines;
  const std::int64_t now = now_ns();
  for (auto& [key, f] : foreign_) {
    const auto& [agent, writer] = key;
    if (f.reported || excused(agent, writer, f) || (!all && now - f.first_ns < kGraceNs)) continue;
    f.reported = true;
    std::ostringstream line;
    line << "foreign writer on " << dds::command_topic(agent) << ": ignored (writer " << writer << ", "
         << (f.impersonating ? "names another agent, " : "never said hello for " + dds::agent_name(agent) + ", ")
         << f.count << " commands so far)";
    lines.push_back(line.str());
  }
  return lines;
}

std::optional<CommandGate::Prefix> CommandGate::owner(int agent) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return owner_.at(agent);
}

std::uint64_t CommandGate::foreign_commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& [key, f] : foreign_)
    if (!excused(key.first, key.second, f)) n += f.count;
  return n;
}

}  // namespace herd::world
