// The whole method in one process, without DDS: the reference the distributed run must match.
#include "herd/local_run.hpp"

#include "herd/tick_engine.hpp"
#include "herd/strategy_registry.hpp"

#include <cmath>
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

LocalRunResult run_local(const Scenario& scenario, RunMetrics* metrics, const TickObserver& observer,
                         const TickStart& on_tick_start) {
  LocalRunHooks hooks;
  hooks.observer = observer;
  hooks.on_tick_start = on_tick_start;
  hooks.at_end = [metrics](const TickEngine& engine, RunEnd) {
    if (metrics) *metrics = engine.metrics();
  };
  return run_local(scenario, hooks);
}

LocalRunResult run_local(const Scenario& scenario, const LocalRunHooks& hooks) {
  TickEngine engine(scenario, hooks.recorder);
  const WorldModel& world = engine.world();
  const auto dog = make_sheepdog_strategy(scenario.def.dog_strategy, sheepdog_config(scenario), scenario.map);
  std::vector<SheepController> sheep;
  for (int id : scenario.formation.ids)
    sheep.emplace_back(scenario.formation, id, scenario.def.control, scenario.def.max_speed_of(id));

  LocalRunResult result;
  std::optional<RunEnd> end;
  while (!(end = engine.begin_tick())) {
    dog->observe_sheep(sheep_positions(world));
    const SheepdogStep ds = dog->step(world.position(kSheepdogId), world.c_F(), world.t());
    if (hooks.on_tick_start) hooks.on_tick_start(world, ds);
    for (const SheepController& s : sheep) engine.command(s.id(), s.command(world.observe_sheep(s.id())));
    engine.command(kSheepdogId, ds.v);
    engine.guidance(ds.phase, ds.waypoint);
    if ((end = engine.close_tick())) break;
    engine.advance();
    if (hooks.observer) hooks.observer(world, ds, engine.metrics());
  }
  result.end = *end;
  result.reached_goal = *end == RunEnd::GoalReached;
  result.stalled = *end == RunEnd::Stalled || *end == RunEnd::Blocked;
  result.sim_time_s = world.t();
  result.ticks = world.tick();
  if (hooks.at_end) hooks.at_end(engine, *end);
  return result;
}

}  // namespace herd
