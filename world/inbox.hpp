// Where the world collects the agents' commands as they arrive on DDS threads.
#pragma once

#include "herd/link_stats.hpp"

#include "herd.h"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace herd::world {

class Inbox {
 public:
  struct Arrival {
    msg::Command command;
    std::int64_t arrived_ns = 0;  // world clock
  };

  explicit Inbox(int agents);

  /// Called on a DDS thread for every command.
  void deliver(const msg::Command& command);
  /// Called on a DDS thread for every hello of this run (herd/hello).
  void hello(int agent);

  /// Lockstep: accept commands tagged `tick` from the agents marked in `waiting` and forget the
  /// earlier ones; wait_all returns once all of those arrived or the deadline passed.
  void expect(std::uint64_t tick, const std::vector<bool>& waiting);
  void wait_all(std::chrono::steady_clock::time_point deadline);
  /// Called on a DDS thread when agent `id` is gone (its last command writer left): the current
  /// tick no longer waits for it, and what it wrote before it left, taken or delivered later,
  /// moves no body and brings it back to no one, until a writer of it is matched again (rejoined).
  void abandon(int id);
  void rejoined(int id);
  /// Commands for the expected tick (nullopt: not arrived).
  std::vector<std::optional<Arrival>> take_expected();
  /// Commands that arrived for an earlier tick than the expected one, since the last call.
  std::vector<Arrival> take_late();
  /// Realtime: the newest command of each agent not taken yet.
  std::vector<std::optional<Arrival>> take_newest();

  /// The newest tick whose observations went out: a command tagged with a later one answers no
  /// observation, and is counted and never applied.
  void published(std::uint64_t tick);
  /// An agent's first command with a wrong tick, reported once.
  struct WrongTick {
    int agent;
    std::uint64_t tagged, published;
  };
  std::vector<WrongTick> take_wrong_ticks();

  /// Agents that said hello since the last call (a restarted agent says it again).
  std::vector<bool> take_hellos();

  /// Per agent: its command stream as received, and what it reports of our observations. Every
  /// arrival counts, also those realtime mode never uses.
  struct LinkCounts {
    SequenceTracker commands;
    ReportedCounts observations;
    std::uint64_t wrong_tick = 0;  ///< commands tagged with a tick not observed yet (not applied)
  };
  std::vector<LinkCounts> link_counts() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t expected_ = 0;
  std::uint64_t published_ = 0;
  std::vector<WrongTick> wrong_ticks_;  // not yet reported
  int pending_ = 0;
  std::vector<bool> waiting_;
  std::vector<std::optional<Arrival>> slot_;
  std::vector<std::optional<Arrival>> newest_;
  std::vector<Arrival> late_;
  std::vector<bool> hello_;
  std::vector<bool> gone_;  // by agent id: no command writer of it matched (abandon .. rejoined)
  std::vector<LinkCounts> counts_;
};

}  // namespace herd::world
