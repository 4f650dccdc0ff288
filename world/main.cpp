// herd-world: loads and validates the scenario, then runs the world over DDS (see world_app.hpp).
#include "world_app.hpp"

#include "herd/dds/fault_transport.hpp"
#include "herd/dds/process.hpp"

#include <spdlog/spdlog.h>


int main(int argc, char** argv) {
  using namespace herd;
  CLI::App app{"herd-world: the world process (kinematics, sensing rule, measurements)"};
  CommonOptions common;
  std::string scenario_path, out_dir = "run", mode;
  world::WorldOptions options;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--out", out_dir, "run directory for the outputs")->capture_default_str();
  app.add_option("--mode", mode, "lockstep or realtime (default: the scenario's)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--startup-timeout", options.startup_timeout_s, "seconds to wait for every agent")
      ->capture_default_str();
  app.add_flag("--adaptive-deadline", options.adaptive_deadline,
               "adapt the lockstep deadline to the round trip even without a fault plan (loss made "
               "outside herd); simulation.deadline_ms still wins");
  bool resume = false;
  app.add_flag("--resume", resume,
               "go on from the last checkpoint in --out (RUN_DIR/checkpoint.json) instead of tick 0: "
               "trajectory.csv and latency.csv are cut back to it, events.log goes on");
  std::string miss_policy;
  app.add_option("--miss-policy", miss_policy, "lockstep: a missing command is held (hold) or zero (zero)")
      ->check(CLI::IsMember({"hold", "zero"}));
  add_common_options(app, common);
  CLI11_PARSE(app, argc, argv);

  try {
    setup_logging("world", common.log_level);
    install_stop_signals();
    herd::dds::install_partition_signals();
    options.domain = resolve_domain(common);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }

  std::optional<Scenario> scenario;
  std::string text;
  try {
    text = read_text_file(scenario_path);
    scenario.emplace(build_scenario(parse_scenario(text, scenario_path)));
    // A fault plan file wins over the scenario's section; its names must exist in this scenario.
    options.node = resolve_node_options(common, "world",
                                        process_names(static_cast<int>(scenario->formation.ids.size())));
    if (!options.node.faults && !scenario->def.faults.empty()) {
      options.node.faults = scenario->def.faults;
    }
  } catch (const ScenarioError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (const std::string& w : scenario->formation.warnings) spdlog::warn("{}: {}", scenario_path, w);
  options.mode = mode.empty() ? scenario->def.simulation.mode
                              : (mode == "realtime" ? TimeMode::Realtime : TimeMode::Lockstep);
  if (options.mode == TimeMode::Realtime && options.node.faults && has_simulated_links(*options.node.faults)) {
    spdlog::error("faults.links[].clock: simulated links need lockstep mode (realtime ticks on the wall clock): "
                  "drop --mode realtime or use clock: wall");
    return kExitBadInput;
  }
  options.out_dir = out_dir;
  options.run_id = common.run_id;
  if (resume) {
    // Bad input, not a runtime failure: the directory holds no checkpoint of this run.
    try {
      const std::string file = checkpoint_path(out_dir);
      options.resume = read_checkpoint(file, static_cast<int>(scenario->formation.ids.size()) + 1);
      const Checkpoint& c = *options.resume;
      if (c.scenario_hash != text_hash(text))
        throw ScenarioError(file, "scenario_hash", "written for another scenario text ('" + c.scenario +
                                                       "') than " + scenario_path);
      if (!mode.empty() && mode != c.mode)
        throw ScenarioError(file, "mode", "the run went in " + c.mode + " mode, not " + mode + " (drop --mode)");
      if (!common.run_id.empty() && common.run_id != c.run_id)
        throw ScenarioError(file, "run_id", "the checkpoint is of run " + c.run_id + ", not " + common.run_id);
      options.mode = c.mode == "realtime" ? TimeMode::Realtime : TimeMode::Lockstep;
      options.run_id = c.run_id;
    } catch (const ScenarioError& e) {
      spdlog::error("{}", e.what());
      return kExitBadInput;
    }
  }
  if (!miss_policy.empty())
    scenario->def.simulation.miss_policy = miss_policy == "zero" ? MissPolicy::Zero : MissPolicy::Hold;

  try {
    world::WorldApp world(std::move(*scenario), std::move(text), options);
    return world.run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntime;
  }
}
