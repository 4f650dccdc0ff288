// The tick engine's side of the network in simulated time: commands in flight back to the
// world, the newest-arrived rule, the miss policy, and the ages of what each agent acts under.
#include "herd/tick_engine.hpp"

#include "herd/agent_name.hpp"
#include "herd/metrics.hpp"

namespace herd {

namespace {
constexpr const char* kWorld = "world";

nlohmann::json percentiles_ms(const std::vector<double>& v) {
  return {{"p50", percentile(v, 50)}, {"p95", percentile(v, 95)}, {"p99", percentile(v, 99)},
          {"max", percentile(v, 100)}, {"samples", v.size()}};
}
}  // namespace

struct TickEngine::Sim {
  struct InForce {
    std::uint64_t sent = 0, state_tick = 0;
  };
  SimNetwork network;
  std::vector<DelayLine<SimCommand>> commands;  // by agent id
  std::vector<std::optional<InForce>> in_force;
  std::vector<double> observation_age_ms, command_age_ms;
};

void TickEngine::simulate(const FaultPlan& plan, SimDelivery delivery) {
  const std::size_t agents = scenario_.formation.ids.size() + 1;
  sim_ = std::make_shared<Sim>(Sim{SimNetwork(plan, scenario_.def.simulation.dt, delivery),
                                   std::vector<DelayLine<SimCommand>>(agents),
                                   std::vector<std::optional<Sim::InForce>>(agents), {}, {}});
}

std::optional<std::uint64_t> TickEngine::observation_arrival(int id) {
  return sim_->network.arrival(kWorld, agent_name(id), world_.tick());
}

void TickEngine::answer(int id, const SimCommand& command) {
  if (const auto at = sim_->network.arrival(agent_name(id), kWorld, world_.tick()))
    sim_->commands.at(id).send(world_.tick(), *at, command);
}

std::vector<int> TickEngine::apply_arrived(const std::vector<bool>& up) {
  std::vector<int> rejected;
  for (int id = 0; id < static_cast<int>(sim_->commands.size()); ++id) {
    if (!up.at(id)) continue;
    if (auto c = sim_->commands[id].take(world_.tick())) {
      sim_->in_force[id] = Sim::InForce{c->sent, c->payload.state_tick};
      if (!command(id, c->payload.v)) rejected.push_back(id);
      if (id == kSheepdogId) guidance(c->payload.phase, c->payload.waypoint);
    } else if (scenario_.def.simulation.miss_policy == MissPolicy::Zero) {
      command(id, Vec2::Zero());
      sim_->in_force[id].reset();  // no command of the agent's in force: no age
    }
    record_ages(id);
  }
  return rejected;
}

void TickEngine::record_ages(int id) {
  const auto& f = sim_->in_force[id];
  if (!f) return;
  const double ms = scenario_.def.simulation.dt * 1000.0;
  const double observation = double(f->sent - f->state_tick) * ms, command = double(world_.tick() - f->sent) * ms;
  sim_->observation_age_ms.push_back(observation);
  sim_->command_age_ms.push_back(command);
  if (recorder_) recorder_->age(world_.tick(), agent_name(id), observation, command);
}

nlohmann::json TickEngine::sim_summary() const {
  if (!sim_) return nullptr;
  return {{"delivery", to_string(sim_->network.delivery())},
          {"observation_age_ms", percentiles_ms(sim_->observation_age_ms)},
          {"command_age_ms", percentiles_ms(sim_->command_age_ms)}};
}

}  // namespace herd
