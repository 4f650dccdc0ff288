// The whole method in one process, without DDS: the reference the distributed run must match.
#include "herd/local_run.hpp"

#include "herd/tick_engine.hpp"
#include "herd/strategy_registry.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

namespace herd {

SheepdogConfig sheepdog_config(const Scenario& scenario) {
  SheepdogConfig c;
  for (const CellIndex& w : scenario.plan.waypoints) c.waypoints.push_back(scenario.map.centre(w));
  if (c.waypoints.size() == 1) c.waypoints.push_back(c.waypoints.front());
  c.goal = scenario.def.goal;
  c.R_F = scenario.formation.R_F;
  c.speed = scenario.def.dog_speed;
  c.params = scenario.def.control;
  const Formation& f = scenario.formation;
  for (const Edge& e : f.edges)
    c.edges.push_back({static_cast<std::size_t>(f.index_of(e.from)), static_cast<std::size_t>(f.index_of(e.to)), e.d});
  return c;
}

std::vector<Vec2> sheep_positions(const WorldModel& world) {
  std::vector<Vec2> out;
  for (int id : world.scenario().formation.ids) out.push_back(world.position(id));
  return out;
}

namespace {

// What an agent is shown, as the world would put it in an observation of this tick's state.
struct Shown {
  SheepObservation sheep;
  std::vector<Vec2> flock;  // the sheepdog: every sheep
  Vec2 self = Vec2::Zero(), c_F = Vec2::Zero();
  double t = 0.0;
};

Shown shown(const WorldModel& world, int id) {
  Shown s;
  if (id != kSheepdogId) {
    s.sheep = world.observe_sheep(id);
    return s;
  }
  s.flock = sheep_positions(world);
  s.self = world.position(kSheepdogId);
  s.c_F = world.c_F();
  s.t = world.t();
  return s;
}

// Every agent of the run, in this process.
struct Agents {
  std::unique_ptr<SheepdogStrategy> dog;
  std::vector<std::unique_ptr<SheepLaw>> sheep;  // the law the scenario names, from the registry
  SheepdogStep last;  // the sheepdog's last step
};

// One tick through the network in simulated time: what is shown now sets off, each agent
// answers the newest of what reached it, and the world applies the newest answer that came back.
void simulated_tick(TickEngine& engine, Agents& agents, std::vector<DelayLine<Shown>>& lines) {
  const WorldModel& world = engine.world();
  const Formation& f = world.scenario().formation;
  for (int id = 0; id < static_cast<int>(lines.size()); ++id)
    if (const auto at = engine.observation_arrival(id)) lines[id].send(world.tick(), *at, shown(world, id));
  for (int id = 0; id < static_cast<int>(lines.size()); ++id) {
    const auto o = lines[id].take(world.tick());
    if (!o) continue;
    SimCommand c;
    c.state_tick = o->sent;
    if (id == kSheepdogId) {
      agents.dog->observe_sheep(o->payload.flock);
      agents.last = agents.dog->step(o->payload.self, o->payload.c_F, o->payload.t);
      c.v = agents.last.v;
      c.phase = agents.last.phase;
      c.waypoint = agents.last.waypoint;
    } else {
      c.v = agents.sheep[static_cast<std::size_t>(f.index_of(id))]->command(o->payload.sheep);
    }
    engine.answer(id, c);
  }
  engine.apply_arrived(std::vector<bool>(lines.size(), true));
}

// One tick with every message there at once: the method as MODEL.md states it.
void direct_tick(TickEngine& engine, Agents& agents) {
  const WorldModel& world = engine.world();
  agents.dog->observe_sheep(sheep_positions(world));
  agents.last = agents.dog->step(world.position(kSheepdogId), world.c_F(), world.t());
  for (const auto& s : agents.sheep) engine.command(s->id(), s->command(world.observe_sheep(s->id())));
  engine.command(kSheepdogId, agents.last.v);
  engine.guidance(agents.last.phase, agents.last.waypoint);
}

// Ticks until the engine says the run is over, and why.
RunEnd tick_to_the_end(TickEngine& engine, Agents& agents, std::vector<DelayLine<Shown>>& lines,
                       const LocalRunHooks& hooks) {
  const WorldModel& world = engine.world();
  while (true) {
    if (const std::optional<RunEnd> end = engine.begin_tick()) return *end;
    if (engine.simulated())
      simulated_tick(engine, agents, lines);
    else
      direct_tick(engine, agents);
    if (hooks.on_tick_start) hooks.on_tick_start(world, agents.last);
    if (const std::optional<RunEnd> end = engine.close_tick()) return *end;
    engine.advance();
    if (hooks.observer) hooks.observer(world, agents.last, engine.metrics());
  }
}

}  // namespace

LocalRunResult run_local(const Scenario& scenario, const LocalRunHooks& hooks) {
  TickEngine engine(scenario, hooks.recorder);
  if (hooks.plan && has_simulated_links(*hooks.plan)) engine.simulate(*hooks.plan, hooks.delivery);
  const WorldModel& world = engine.world();
  Agents agents{make_sheepdog_strategy(scenario.def.dog_strategy, sheepdog_config(scenario), scenario.map), {}, {}};
  for (int id : scenario.formation.ids)
    agents.sheep.push_back(make_sheep_law(scenario.def.sheep_law, scenario.formation, id, scenario.def.control,
                                          scenario.def.max_speed_of(id)));
  std::vector<DelayLine<Shown>> lines(scenario.formation.ids.size() + 1);

  LocalRunResult result;
  RunEnd end;
  try {
    end = tick_to_the_end(engine, agents, lines, hooks);
  } catch (const WriteError& e) {
    if (!hooks.at_write_error) throw;
    hooks.at_write_error(engine, e);
    result.sim_time_s = world.t();
    result.ticks = world.tick();
    result.metrics = engine.metrics();
    result.state_digest = engine.state_digest().hex();
    return result;
  }
  result.end = end;
  result.reached_goal = end == RunEnd::GoalReached;
  result.stalled = end == RunEnd::Stalled || end == RunEnd::Blocked;
  result.sim_time_s = world.t();
  result.ticks = world.tick();
  result.metrics = engine.metrics();
  result.state_digest = engine.state_digest().hex();
  if (hooks.at_end) hooks.at_end(engine, end);
  return result;
}

}  // namespace herd
