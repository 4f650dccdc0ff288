// Crashes and partitions at planned ticks (herd/fault_schedule.hpp).
#include "herd/fault_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace herd {

namespace {
// "sheepdog" -> 0, "sheep-N" -> N, anything else (the world) -> -1.
int agent_of(const std::string& process) {
  if (process == "sheepdog") return 0;
  const std::string prefix = "sheep-";
  if (process.rfind(prefix, 0) != 0) return -1;
  return std::stoi(process.substr(prefix.size()));
}
}  // namespace

std::uint64_t first_tick_at(double t, double dt) {
  if (t <= 0.0) return 0;
  auto k = static_cast<std::uint64_t>(std::ceil(t / dt));
  while (k > 0 && double(k - 1) * dt >= t) --k;
  while (double(k) * dt < t) ++k;
  return k;
}

FaultSchedule::FaultSchedule(const FaultPlan& plan, double dt) {
  for (const CrashFault& c : plan.crashes) {
    const int id = agent_of(c.process);
    if (id < 0) continue;
    changes_.push_back({first_tick_at(c.at, dt), id, false, false, "crashed as planned"});
    if (c.restart_after)
      changes_.push_back({first_tick_at(c.at + *c.restart_after, dt), id, true, true, "restarted as planned"});
  }
  for (const PartitionFault& p : plan.partitions)
    for (const std::string& process : p.processes) {
      const int id = agent_of(process);
      if (id < 0) continue;
      changes_.push_back({first_tick_at(p.from, dt), id, false, false, "partitioned as planned"});
      changes_.push_back({first_tick_at(p.to, dt), id, true, false, "partition healed as planned"});
    }
  std::stable_sort(changes_.begin(), changes_.end(),
                   [](const PlannedChange& a, const PlannedChange& b) { return a.tick < b.tick; });
}

std::vector<PlannedChange> FaultSchedule::at(std::uint64_t tick) const {
  std::vector<PlannedChange> out;
  for (const PlannedChange& c : changes_)
    if (c.tick == tick) out.push_back(c);
  return out;
}

bool FaultSchedule::has_change(std::uint64_t tick) const {
  return std::any_of(changes_.begin(), changes_.end(), [tick](const PlannedChange& c) { return c.tick == tick; });
}

bool FaultSchedule::involves(int id) const {
  return std::any_of(changes_.begin(), changes_.end(), [id](const PlannedChange& c) { return c.agent == id; });
}

}  // namespace herd
