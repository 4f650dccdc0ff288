// The part of summary.json every run has (herd/run_summary.hpp).
#include "herd/run_summary.hpp"

#include "herd/agent_name.hpp"
#include "herd/plan_json.hpp"

namespace herd {

RunEnding ending_of(RunEnd end) { return {end_reason(end), exit_code(end), end == RunEnd::GoalReached}; }

nlohmann::json outcome_figures(const Scenario& scenario, const WorldModel& world, const RunMetrics& metrics) {
  const Vec2 cf = world.c_F();
  nlohmann::json s;
  s["strategy"] = scenario.def.dog_strategy;
  s["sheep_law"] = scenario.def.sheep_law;
  s["sim_time_s"] = world.t();
  s["ticks"] = world.tick();
  s["dt"] = scenario.def.simulation.dt;
  s["path_length_m"] = scenario.plan.path_length_m;
  s["waypoints"] = scenario.plan.waypoints.size();
  s["R_F"] = scenario.formation.R_F;
  s["eps"] = scenario.eps;
  s["final_c_F"] = to_json(cf);
  s["final_distance_to_goal_m"] = (cf - scenario.def.goal).norm();
  s["cf_travel_m"] = metrics.cf_travel_m();
  s["dog_travel_m"] = metrics.dog_travel_m();
  s["max_distortion"] = metrics.max_distortion();
  s["mean_distortion"] = metrics.mean_distortion();
  s["contacts"] = metrics.contacts();
  s["min_clearance_m"] = metrics.min_clearance_m();
  s["min_sheep_distance_m"] = metrics.min_sheep_distance_m();
  return s;
}

nlohmann::json run_summary(const Scenario& scenario, const TickEngine& engine, const RunEnding& ending,
                           const std::string& mode, const RunTimes& times) {
  nlohmann::json s;
  s["scenario"] = scenario.def.name;
  s["reached_goal"] = ending.reached_goal;
  s["end_reason"] = ending.reason;
  s["exit_code"] = ending.exit_code;
  s["mode"] = mode;
  s["wall_time_s"] = times.wall_s;
  s["startup_s"] = times.startup_s;
  s["real_time_factor"] = times.ticking_s > 0 ? engine.world().t() / times.ticking_s : 0.0;
  s.update(outcome_figures(scenario, engine.world(), engine.metrics()));
  s["state_digest"] = engine.state_digest().hex();
  // The world process replaces this with its own per-agent figures, claims_refused among them.
  for (int id = 0; id <= engine.world().sheep_count(); ++id)
    s["agents"][agent_name(id)]["claims_refused"] = engine.claims_refused(id);
  if (engine.simulated()) s["simulated_network"] = engine.sim_summary();
  return s;
}

}  // namespace herd
