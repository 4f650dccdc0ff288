// herd run --in-process: the whole method in this one process (herd::run_local), without DDS.
#include "in_process.hpp"

#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/local_run.hpp"
#include "herd/run_recorder.hpp"
#include "herd/run_summary.hpp"

namespace herd::cli {

namespace {

nlohmann::json run_to_the_end(const Scenario& scenario, const std::filesystem::path& dir, const FaultPlan* plan,
                              SimDelivery delivery) {
  RunRecorder recorder(dir.string(), scenario);
  recorder.event(0.0, "startup: scenario " + scenario.def.name + ", " + std::to_string(scenario.formation.ids.size()) +
                          " sheep and the sheepdog, in one process (no DDS)");
  const std::int64_t started = now_ns();
  nlohmann::json summary;
  LocalRunHooks hooks;
  hooks.recorder = &recorder;
  hooks.plan = plan;
  hooks.delivery = delivery;
  hooks.at_end = [&](const TickEngine& engine, RunEnd end) {
    const double wall_s = (now_ns() - started) / 1e9;
    summary = run_summary(scenario, engine, ending_of(end), "in-process", {wall_s, 0.0, wall_s});
    recorder.event(engine.world().t(), "end: " + std::string(end_reason(end)));
  };
  run_local(scenario, hooks);
  recorder.close();
  recorder.summary(summary);
  return summary;
}

}  // namespace

nlohmann::json run_in_process(const Scenario& scenario, const std::filesystem::path& dir, const FaultPlan* plan,
                              SimDelivery delivery) {
  try {
    return run_to_the_end(scenario, dir, plan, delivery);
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
