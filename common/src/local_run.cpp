// The whole method in one process, without DDS: the reference the distributed run must match.
#include "herd/local_run.hpp"

#include "herd/strategy_registry.hpp"

#include <cmath>
#include <optional>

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

LocalRunResult run_local(const Scenario& scenario, RunMetrics* metrics,
                         const TickObserver& observer, const TickStart& on_tick_start) {
  WorldModel world(scenario);
  std::optional<RunMetrics> own;
  if (!metrics) metrics = &own.emplace(world);
  const auto dog = make_sheepdog_strategy(scenario.def.dog_strategy, sheepdog_config(scenario), scenario.map);
  std::vector<SheepController> sheep;
  for (int id : scenario.formation.ids)
    sheep.emplace_back(scenario.formation, id, scenario.def.control,
                       scenario.def.max_speed_of(id));

  const auto max_ticks = static_cast<std::uint64_t>(
      std::llround(scenario.def.simulation.max_time / scenario.def.simulation.dt));
  LocalRunResult result;
  while (world.tick() < max_ticks) {
    dog->observe_sheep(sheep_positions(world));
    const SheepdogStep ds = dog->step(world.position(kSheepdogId), world.c_F(), world.t());
    if (on_tick_start) on_tick_start(world, ds);
    if (ds.phase == Phase::Done || ds.phase == Phase::Stalled) {
      result.reached_goal = ds.phase == Phase::Done;
      result.stalled = ds.phase == Phase::Stalled;
      break;
    }
    for (const SheepController& s : sheep) world.set_command(s.id(), s.command(world.observe_sheep(s.id())));
    world.set_command(kSheepdogId, ds.v);
    metrics->add_contacts(world.step().contacts);
    metrics->record(world);
    if (observer) observer(world, ds, *metrics);
  }
  result.sim_time_s = world.t();
  result.ticks = world.tick();
  return result;
}

}  // namespace herd
