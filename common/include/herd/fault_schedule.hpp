// Crashes and partitions at planned ticks: the world of a lockstep run takes an agent out of the
// tick at the tick its crash or partition is planned for, and back at the tick of its restart or
// heal, whenever on the wall clock the signal itself lands. So the trajectory does not depend on
// how fast the supervisor or the machine is.
#pragma once

#include "herd/fault_plan.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace herd {

/// The first tick k with k * dt >= t, in the arithmetic of the clock the supervisor follows
/// (the world's t = tick * dt): the tick at which herd run acts on a fault planned for t.
std::uint64_t first_tick_at(double t, double dt);

struct PlannedChange {
  std::uint64_t tick = 0;
  int agent = 0;                ///< agent id (0 the sheepdog)
  bool up = false;              ///< back (restart or heal), or out (crash or partition)
  bool restart = false;         ///< back as a new process: wait for its hello
  std::string why;              ///< for events.log
};

class FaultSchedule {
 public:
  /// The crashes and partitions of agents in `plan` (the world's own crash is not planned here:
  /// a new world goes on from its checkpoint).
  FaultSchedule(const FaultPlan& plan, double dt);

  /// Whether the plan has anything for the schedule.
  bool empty() const { return changes_.empty(); }
  /// The changes planned for tick `tick`, in the order of the plan.
  std::vector<PlannedChange> at(std::uint64_t tick) const;
  /// Whether `tick` has a planned change (the world publishes its clock on such a tick, so the
  /// supervisor acts on it at once).
  bool has_change(std::uint64_t tick) const;
  /// Whether agent `id` has anything planned (its death is then no news to the world).
  bool involves(int id) const;

 private:
  std::vector<PlannedChange> changes_;
};

}  // namespace herd
