// herd run --in-process: the whole method in this one process (herd::run_local), without DDS.
#include "in_process.hpp"

#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/local_run.hpp"
#include "herd/run_recorder.hpp"

#include <cmath>

namespace herd::cli {

namespace {

nlohmann::json run_to_the_end(const Scenario& scenario, const std::filesystem::path& dir) {
  RunRecorder recorder(dir.string(), scenario);
  recorder.event(0.0, "startup: scenario " + scenario.def.name + ", " + std::to_string(scenario.formation.ids.size()) +
                          " sheep and the sheepdog, in one process (no DDS)");
  const auto max_ticks = static_cast<std::uint64_t>(
      std::llround(scenario.def.simulation.max_time / scenario.def.simulation.dt));
  WorldModel probe(scenario);
  RunMetrics metrics(probe);
  SheepdogStep last;
  nlohmann::json outcome;
  const std::int64_t started = now_ns();
  // Rows and events as the world records them: the state a tick starts from, with the
  // sheepdog's phase and waypoint for it; and at max_time one more row, not integrated.
  const LocalRunResult result = run_local(
      scenario, &metrics,
      [&](const WorldModel& world, const SheepdogStep&, const RunMetrics& m) {
        if (world.tick() == max_ticks) {
          recorder.row(world, last.phase, last.waypoint);
          outcome = outcome_figures(scenario, world, m);
        }
      },
      [&](const WorldModel& world, const SheepdogStep& step) {
        for (const std::string& e : step.events) recorder.event(world.t(), e);
        recorder.row(world, step.phase, step.waypoint);
        last = step;
        if (step.phase == Phase::Done || step.phase == Phase::Stalled)
          outcome = outcome_figures(scenario, world, metrics);
      });
  const double wall_s = (now_ns() - started) / 1e9;
  const std::string reason =
      result.reached_goal ? "goal reached" : (result.stalled ? "the sheepdog stalled" : "max_time reached");
  recorder.event(result.sim_time_s, "end: " + reason);

  nlohmann::json s = {{"scenario", scenario.def.name}, {"reached_goal", result.reached_goal},
                      {"end_reason", reason},          {"exit_code", result.reached_goal ? kExitGoalReached : kExitNotReached},
                      {"mode", "in-process"},          {"wall_time_s", wall_s},
                      {"startup_s", 0.0},              {"real_time_factor", wall_s > 0 ? result.sim_time_s / wall_s : 0.0}};
  s.update(outcome);
  recorder.flush();
  recorder.summary(s);
  recorder.close();
  return s;
}

}  // namespace

nlohmann::json run_in_process(const Scenario& scenario, const std::filesystem::path& dir) {
  try {
    return run_to_the_end(scenario, dir);
  } catch (const WriteError& e) {
    // The outputs are incomplete: never a success. Say so in a summary if one still fits.
    nlohmann::json s = {{"scenario", scenario.def.name}, {"reached_goal", false}, {"mode", "in-process"},
                        {"exit_code", kExitRuntime},     {"failure", e.what()},   {"end_reason", std::string("write failed: ") + e.what()}};
    try {
      write_file_atomic((dir / "summary.json").string(), s.dump(2) + "\n");
    } catch (const WriteError&) {
    }
    return s;
  }
}

}  // namespace herd::cli
