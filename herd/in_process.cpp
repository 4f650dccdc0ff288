// herd run --in-process: the whole method in this one process (herd::run_local), without DDS.
#include "in_process.hpp"

#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/local_run.hpp"
#include "herd/run_recorder.hpp"
#include "herd/run_summary.hpp"

#include <optional>

namespace herd::cli {

namespace {

/// The summary of a run whose outputs are incomplete: never a success, the state it stopped in.
nlohmann::json failed_summary(const Scenario& scenario, const TickEngine& engine, const WriteError& e,
                              const RunTimes& times) {
  const RunEnding ending{std::string("write failed: ") + e.what(), kExitRuntime, false};
  nlohmann::json s = run_summary(scenario, engine, ending, "in-process", times);
  s["failure"] = e.what();
  return s;
}

/// A failed run's summary.json, if it still fits.
nlohmann::json write_if_it_fits(const std::filesystem::path& dir, const nlohmann::json& s) {
  try {
    write_file_atomic((dir / "summary.json").string(), s.dump(2) + "\n");
  } catch (const WriteError&) {
  }
  return s;
}

/// Runs to the end and writes every output while the engine's state is there to summarise, also
/// when a write fails. `failed`: some write did.
nlohmann::json run_to_the_end(const Scenario& scenario, RunRecorder& recorder, const FaultPlan* plan,
                              SimDelivery delivery, bool& failed) {
  const std::int64_t started = now_ns();
  const auto times = [started] {
    const double wall_s = (now_ns() - started) / 1e9;
    return RunTimes{wall_s, 0.0, wall_s};
  };
  nlohmann::json summary;
  LocalRunHooks hooks;
  hooks.recorder = &recorder;
  hooks.plan = plan;
  hooks.delivery = delivery;
  hooks.at_write_error = [&](const TickEngine& engine, const WriteError& e) {
    summary = failed_summary(scenario, engine, e, times());
    failed = true;
  };
  hooks.at_end = [&](const TickEngine& engine, RunEnd end) {
    try {
      recorder.event(engine.world().t(), "end: " + std::string(end_reason(end)));
      recorder.close();
      summary = run_summary(scenario, engine, ending_of(end), "in-process", times());
      recorder.summary(summary);
    } catch (const WriteError& e) {
      hooks.at_write_error(engine, e);
    }
  };
  run_local(scenario, hooks);
  return summary;
}

}  // namespace

nlohmann::json run_in_process(const Scenario& scenario, const std::filesystem::path& dir, const FaultPlan* plan,
                              SimDelivery delivery) {
  std::optional<RunRecorder> recorder;
  try {
    recorder.emplace(dir.string(), scenario);
    recorder->event(0.0, "startup: scenario " + scenario.def.name + ", " +
                             std::to_string(scenario.formation.ids.size()) +
                             " sheep and the sheepdog, in one process (no DDS)");
  } catch (const WriteError& e) {
    return write_if_it_fits(dir, failed_summary(scenario, TickEngine(scenario, nullptr), e, {}));  // no tick ran
  }
  bool failed = false;
  const nlohmann::json summary = run_to_the_end(scenario, *recorder, plan, delivery, failed);
  return failed ? write_if_it_fits(dir, summary) : summary;
}

}  // namespace herd::cli
