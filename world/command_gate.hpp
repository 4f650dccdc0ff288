// Which writer may command which body: every command must come on its agent's own topic and name
// that agent, and without DDS Security the world also locks each command topic onto the
// participant that said hello for that agent. Everything else is ignored, counted and reported.
#pragma once

#include "herd.h"

#include <fastdds/rtps/common/Guid.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace herd::world {

class CommandGate {
 public:
  using Guid = eprosima::fastrtps::rtps::GUID_t;
  using Prefix = eprosima::fastrtps::rtps::GuidPrefix_t;

  /// `lock`: hold each command topic to the hello's participant (off with DDS Security, whose
  /// permissions already let no one else write there, and where an agent could otherwise lock
  /// another's topic by saying hello in its name).
  CommandGate(int agents, bool lock);

  /// A hello for `agent` from `writer` (DDS thread): that participant owns the agent's command
  /// topic from now on. The latest hello wins, since a restarted agent is a new participant.
  void hello(int agent, const Guid& writer);

  /// Whether a command that came on `topic_agent`'s command topic from `writer` may be used
  /// (DDS thread). A refused one is counted against its writer.
  bool admit(int topic_agent, const msg::Command& command, const Guid& writer);

  /// Lines for events.log, one per foreign writer ("foreign writer on herd/cmd/...: ignored"),
  /// each once. A writer is reported after a grace of 1 s, in which a restarted agent's hello
  /// may still arrive behind its first commands (they travel on different writers); `all`
  /// reports the rest without the grace (the end of the run).
  std::vector<std::string> take_reports(bool all);

  /// The participant that said the latest hello for `agent`, if any.
  std::optional<Prefix> owner(int agent) const;

  /// Commands ignored from foreign writers (not those of a restarted agent whose hello came late).
  std::uint64_t foreign_commands() const;

 private:
  struct Foreign {
    std::int64_t first_ns = 0;
    std::uint64_t count = 0;
    bool impersonating = false;  // named another agent than its topic's
    bool reported = false;
  };
  bool excused(int agent, const Guid& writer, const Foreign& f) const;

  mutable std::mutex mutex_;
  const bool lock_;
  std::vector<std::optional<Prefix>> owner_;
  std::vector<std::set<Prefix>> greeted_;  // every participant that ever said hello for the agent
  std::map<std::pair<int, Guid>, Foreign> foreign_;
};

}  // namespace herd::world
