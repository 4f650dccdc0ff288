// The network in simulated time (herd/sim_network.hpp): arrival ticks from the plan's seed.
#include "herd/sim_network.hpp"

#include <cmath>

namespace herd {

SimDelivery sim_delivery(const std::string& qos) {
  return qos.rfind("best_effort", 0) == 0 ? SimDelivery::BestEffort : SimDelivery::Reliable;
}

const char* to_string(SimDelivery d) { return d == SimDelivery::Reliable ? "reliable" : "best_effort"; }

bool has_simulated_links(const FaultPlan& plan) {
  for (const LinkFault& l : plan.links)
    if (l.clock == LinkClock::Simulated) return true;
  return false;
}

bool has_wall_links(const FaultPlan& plan) {
  for (const LinkFault& l : plan.links)
    if (l.clock == LinkClock::Wall) return true;
  return false;
}

bool has_wire_faults(const FaultPlan& plan) {
  return has_wall_links(plan) || !plan.crashes.empty() || !plan.partitions.empty();
}

// The slack absorbs the rounding of ms / dt: 100 ms at dt = 0.02 s is 5 ticks, never 6.
std::uint64_t delay_ticks(double ms, double dt) {
  if (ms <= 0.0) return 0;
  return static_cast<std::uint64_t>(std::ceil(ms / (dt * 1000.0) - 1e-9));
}

SimNetwork::SimNetwork(const FaultPlan& plan, double dt, SimDelivery delivery)
    : plan_(plan), dt_(dt), delivery_(delivery) {}

// The first rule that matches decides, as on the wire; a rule on the wall clock leaves the link
// clean here (the fault transport acts on it).
LinkModel* SimNetwork::model(const std::string& sender, const std::string& receiver) {
  const auto key = std::make_pair(sender, receiver);
  auto it = models_.find(key);
  if (it == models_.end()) {
    const LinkFault* rule = plan_.link(sender, receiver);
    std::unique_ptr<LinkModel> m;
    if (rule && rule->clock == LinkClock::Simulated)
      m = std::make_unique<LinkModel>(*rule, link_seed(plan_.seed, sender, receiver));
    it = models_.emplace(key, std::move(m)).first;
  }
  return it->second.get();
}

// Sample `sent + 1` of the link's one stream (the chain of Gilbert-Elliott starts before 1).
// Attempt a of a reliable repair leaves a repair intervals after the first: one tick for the
// receiver to see the gap, and the round trip of its request and the resend (2 x delay_ms).
std::optional<std::uint64_t> SimNetwork::arrival(const std::string& sender, const std::string& receiver,
                                                 std::uint64_t sent) {
  LinkModel* m = model(sender, receiver);
  if (!m) return sent;
  const std::uint64_t sequence = sent + 1;
  const double repair_ms = dt_ * 1000.0 + 2.0 * m->fault().delay_ms;
  const std::uint32_t attempts = delivery_ == SimDelivery::Reliable ? kMaxAttempts : 1;
  for (std::uint32_t a = 0; a < attempts; ++a) {
    if (m->drop_data(0, sequence, a)) continue;
    const double ms = a * repair_ms + m->delay_ms(mix(sequence, a));
    return sent + delay_ticks(ms, dt_);
  }
  return std::nullopt;
}

}  // namespace herd
