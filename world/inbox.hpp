// Where the world collects the agents' commands as they arrive on DDS threads.
#pragma once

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

  /// Lockstep: forget what was collected and accept only commands tagged `tick`.
  void expect(std::uint64_t tick);
  /// Waits until every agent answered the expected tick or the deadline passes.
  void wait_all(std::chrono::steady_clock::time_point deadline);
  /// Commands for the expected tick (nullopt: not arrived).
  std::vector<std::optional<Arrival>> take_expected();
  /// Realtime: the newest command of each agent not taken yet.
  std::vector<std::optional<Arrival>> take_newest();

  /// Agents that said hello.
  std::vector<bool> hellos() const;
  /// Commands that arrived for an earlier tick than expected, per agent.
  std::vector<std::uint64_t> late() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t expected_ = 0;
  int pending_ = 0;
  std::vector<std::optional<Arrival>> slot_;
  std::vector<std::optional<Arrival>> newest_;
  std::vector<bool> hello_;
  std::vector<std::uint64_t> late_;
};

}  // namespace herd::world
