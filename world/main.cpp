// herd-world: loads and validates the scenario, then runs the world over DDS (see world_app.hpp).
#include "world_app.hpp"

#include "herd/dds/end_process.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <CLI/CLI.hpp>

namespace herd {
namespace {

/// herd-world's command line.
struct WorldArgs {
  CommonOptions common;
  std::string scenario_path, out_dir = "run", mode, miss_policy;
  bool resume = false;
  world::WorldOptions options;
};

void add_options(CLI::App& app, WorldArgs& a) {
  app.add_option("--scenario", a.scenario_path, "scenario YAML file")->required();
  app.add_option("--out", a.out_dir, "run directory for the outputs")->capture_default_str();
  app.add_option("--mode", a.mode, "lockstep or realtime (default: the scenario's)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--startup-timeout", a.options.startup_timeout_s, "seconds to wait for every agent")
      ->capture_default_str();
  app.add_flag("--adaptive-deadline", a.options.adaptive_deadline,
               "adapt the lockstep deadline to the round trip even without a fault plan (loss made "
               "outside herd); simulation.deadline_ms still wins");
  app.add_flag("--resume", a.resume,
               "go on from the last checkpoint in --out (RUN_DIR/checkpoint.json) instead of tick 0: "
               "trajectory.csv and latency.csv are cut back to it, events.log goes on");
  app.add_option("--miss-policy", a.miss_policy, "lockstep: a missing command is held (hold) or zero (zero)")
      ->check(CLI::IsMember({"hold", "zero"}));
  add_common_options(app, a.common);
}

/// The scenario as the file has it (`text`), and the fault plan in force in a.options.node.
/// Throws ScenarioError, std::invalid_argument.
Scenario load(WorldArgs& a, std::string& text) {
  text = read_text_file(a.scenario_path);
  Scenario scenario = build_scenario(parse_scenario(text, a.scenario_path));
  // A fault plan file wins over the scenario's section; its names must exist in this scenario.
  a.options.node = resolve_node_options(a.common, "world",
                                        process_names(static_cast<int>(scenario.formation.ids.size())));
  if (!a.options.node.faults && !scenario.def.faults.empty()) {
    a.options.node.faults = scenario.def.faults;
  }
  return scenario;
}

/// --resume: the checkpoint in --out, which must be of this scenario text, mode and run.
/// Throws ScenarioError: bad input, not a runtime failure.
void resume_from_checkpoint(WorldArgs& a, const Scenario& scenario, const std::string& text) {
  const std::string file = checkpoint_path(a.out_dir);
  a.options.resume = read_checkpoint(file, static_cast<int>(scenario.formation.ids.size()) + 1);
  const Checkpoint& c = *a.options.resume;
  if (c.scenario_hash != text_hash(text))
    throw ScenarioError(file, "scenario_hash", "written for another scenario text ('" + c.scenario +
                                                   "') than " + a.scenario_path);
  if (!a.mode.empty() && a.mode != c.mode)
    throw ScenarioError(file, "mode", "the run went in " + c.mode + " mode, not " + a.mode + " (drop --mode)");
  if (!a.common.run_id.empty() && a.common.run_id != c.run_id)
    throw ScenarioError(file, "run_id", "the checkpoint is of run " + c.run_id + ", not " + a.common.run_id);
  a.options.mode = c.mode == "realtime" ? TimeMode::Realtime : TimeMode::Lockstep;
  a.options.run_id = c.run_id;
}

}  // namespace
}  // namespace herd

int main(int argc, char** argv) {
  using namespace herd;
  CLI::App app{"herd-world: the world process (kinematics, sensing rule, measurements)"};
  WorldArgs a;
  add_options(app, a);
  if (auto code = parse_command_line(app, argc, argv)) return *code;

  try {
    setup_logging("world", a.common.log_level);
    install_stop_signals();
    herd::dds::install_partition_signals();
    a.options.domain = resolve_domain(a.common);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }

  std::optional<Scenario> scenario;
  std::string text;
  try {
    scenario.emplace(load(a, text));
  } catch (const ScenarioError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (const std::string& w : scenario->formation.warnings) spdlog::warn("{}: {}", a.scenario_path, w);
  world::WorldOptions& options = a.options;
  options.mode = a.mode.empty() ? scenario->def.simulation.mode
                                : (a.mode == "realtime" ? TimeMode::Realtime : TimeMode::Lockstep);
  if (options.mode == TimeMode::Realtime && options.node.faults && has_simulated_links(*options.node.faults)) {
    spdlog::error("faults.links[].clock: simulated links need lockstep mode (realtime ticks on the wall clock): "
                  "drop --mode realtime or use clock: wall");
    return kExitBadInput;
  }
  options.out_dir = a.out_dir;
  options.run_id = a.common.run_id;
  if (a.resume) {
    try {
      resume_from_checkpoint(a, *scenario, text);
    } catch (const ScenarioError& e) {
      spdlog::error("{}", e.what());
      return kExitBadInput;
    }
  }
  if (!a.miss_policy.empty())
    scenario->def.simulation.miss_policy = a.miss_policy == "zero" ? MissPolicy::Zero : MissPolicy::Hold;

  try {
    world::WorldApp world(std::move(*scenario), std::move(text), options);
    // Every output is written and the end announced twice: the participant stays (end_process).
    end_process(world.run());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntime;
  }
}
