// herd: the user's command. `herd run` starts and supervises one process per agent and the
// world; `herd plan`, `herd check` and `herd generate` work on scenario files without DDS;
// `herd view` and `herd export` show a run in the browser and write it for Foxglove.
#include "commands.hpp"
#include "generate.hpp"
#include "domain_lock.hpp"
#include "keys.hpp"
#include "export/export_command.hpp"
#include "sweep.hpp"
#include "view/view_command.hpp"

#include "herd/dds/process.hpp"

#include <CLI/CLI.hpp>

namespace {

using namespace herd;

CLI::App* add_run(CLI::App& app, cli::RunOptions& run) {
  auto* run_cmd = app.add_subcommand("run", "run a scenario as separate processes over DDS");
  run_cmd->add_option("scenario", run.scenario, "scenario YAML file (with --resume: default RUN_DIR/scenario.yaml)");
  run_cmd->add_option("--resume", run.resume,
                      "go on with the run in RUN_DIR from its last checkpoint (RUN_DIR/checkpoint.json): a new "
                      "world and agents, the same run id and fault plan")
      ->type_name("RUN_DIR");
  run_cmd->add_option("--out", run.out_dir, "run directory (default: runs/<scenario>-<timestamp>/)");
  run_cmd->add_option("--mode", run.mode, "lockstep or realtime (default: the scenario's)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  run_cmd->add_option("--domain", run.domain,
                      "DDS domain id (default: $HERD_DOMAIN, else the lowest one no other herd run on this "
                      "machine uses, within $HERD_DOMAIN_RANGE, default 0-" + std::to_string(cli::kMaxDomain) + ")")
      ->check(CLI::Range(0, cli::kMaxDomain));
  run_cmd->add_option("--log-level", run.log_level, "the world's log level")->capture_default_str();
  run_cmd->add_option("--agent-log-level", run.agent_log_level, "the agents' log level")
      ->capture_default_str();
  run_cmd->add_option("--startup-timeout", run.startup_timeout_s, "seconds to wait for every agent")
      ->capture_default_str();
  run_cmd->add_flag("!--no-plot", run.plot, "do not draw trajectory.png");
  run_cmd->add_option("--faults", run.faults, "fault plan file (wins over the scenario's faults: section)");
  run_cmd->add_option("--qos", run.qos,
                      "QoS set of the per-tick topics: reliable, reliable_large or best_effort (default: "
                      "$HERD_QOS, else reliable below " + std::to_string(cli::kLargeFormationSheep) +
                          " sheep and reliable_large from there)");
  run_cmd->add_option("--miss-policy", run.miss_policy, "lockstep: a missing command is held (hold) or zero (zero)")
      ->check(CLI::IsMember({"hold", "zero"}));
  run_cmd->add_option("--transport", run.transport,
                      "auto (default: shared memory below " + std::to_string(cli::kLargeFormationSheep) +
                          " sheep without a fault plan, else UDP), udp, or shm (shared memory only; a fault plan "
                          "forces udp); default $HERD_TRANSPORT, else auto")
      ->check(CLI::IsMember({"auto", "udp", "shm"}));
  run_cmd->add_flag_callback("--udp", [&run] { run.transport = "udp"; }, "same as --transport udp");
  run_cmd->add_option("--discovery", run.discovery,
                      "simple (every participant announces itself to all, by multicast), server (a "
                      "discovery server inside herd run: each process learns only its peers), star (every "
                      "process announces itself to the world's participant only, by unicast, no multicast), or "
                      "auto: server from " + std::to_string(cli::kLargeFormationSheep) + " sheep, star from " +
                          std::to_string(cli::kStarSheep) +
                          " (not with --secure or shm, whose runs discover by multicast), or the "
                          "servers ROS_DISCOVERY_SERVER names")
      ->check(CLI::IsMember({"auto", "simple", "server", "star"}))
      ->capture_default_str();
  run_cmd->add_option("--strategy", run.strategy, "sheepdog strategy (paper, routed; default: the scenario's sheepdog.strategy)");
  run_cmd->add_option("--external", run.external,
                      "agents herd run does not start (sheep-4, sheepdog; comma-separated): it prints the "
                      "command and environment that start each one and waits for them like for its own")
      ->delimiter(',')
      ->type_name("NAME[,NAME...]");
  run_cmd->add_flag("--in-process", run.in_process,
                    "run the whole method inside herd itself, without DDS or other processes (the floor "
                    "that shows what distribution costs; lockstep, same outputs)");
  run_cmd->add_flag("--statistics", run.statistics,
                    "enable Fast DDS's statistics topics in every process (for Fast DDS Monitor and the like)");
  run_cmd->add_flag("--view", run.view, "serve the live view in the browser beside the run (prints the URL)");
  run_cmd->add_option("--view-port", run.view_port, "port of --view on 127.0.0.1 (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();

  run_cmd->add_flag("--secure", run.secure,
                    "DDS Security: every process with its own identity and least-privilege permissions");
  run_cmd->add_option("--keys", run.keys, "keystore made by `herd keys` (implies --secure; default: made in DIR/keys)");
  return run_cmd;
}

CLI::App* add_keys(CLI::App& app, cli::KeysOptions& keys) {
  auto* keys_cmd = app.add_subcommand("keys", "make the DDS Security keystore of a scenario's processes (OpenSSL)");
  keys_cmd->add_option("scenario", keys.scenario, "scenario YAML file")->required();
  keys_cmd->add_option("--out", keys.out_dir, "keystore directory")->required();
  keys_cmd->add_option("--days", keys.days, "validity of the identities in days")->capture_default_str();
  return keys_cmd;
}

CLI::App* add_sweep(CLI::App& app, cli::SweepOptions& sweep) {
  auto* sweep_cmd = app.add_subcommand("sweep", "run a grid of experiments (scenario x faults x QoS x mode x strategy x scenario values x seed), compare them");
  sweep_cmd->add_option("spec", sweep.spec, "sweep YAML file")->required();
  sweep_cmd->add_option("--out", sweep.out_dir, "sweep directory (default: runs/<name>-<timestamp>/)");
  sweep_cmd->add_option("--domain-base", sweep.domain_base, "lowest DDS domain of the runs: each takes the lowest one from here that no running run holds")
      ->check(CLI::Range(0, cli::kMaxDomain))
      ->capture_default_str();
  sweep_cmd->add_option("--jobs", sweep.jobs,
                        "runs at a time (default: two per core, here " + std::to_string(cli::default_sweep_jobs()) +
                            "; round trips of parallel runs share the CPUs)")
      ->check(CLI::Range(1, 64));
  return sweep_cmd;
}

CLI::App* add_view(CLI::App& app, cli::ViewOptions& view) {
  auto* view_cmd = app.add_subcommand("view", "watch a live run, or replay a finished one, in the browser");
  view_cmd->add_option("run_dir", view.run_dir, "replay this run directory (default: the live run on the domain)");
  view_cmd->add_option("--domain", view.domain, "DDS domain id of the live run (default: $HERD_DOMAIN, else 0)")
      ->check(CLI::Range(0, cli::kMaxDomain));
  view_cmd->add_option("--keys", view.keys, "a secure run's keystore (herd keys): join as its read-only monitor");
  view_cmd->add_option("--transport", view.transport,
                       "live: the run's transport, udp or shm (herd run logs which it took)")
      ->check(CLI::IsMember({"udp", "shm"}))
      ->capture_default_str();
  view_cmd->add_option("--port", view.port, "port on 127.0.0.1 (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  return view_cmd;
}

CLI::App* add_export(CLI::App& app, cli::ExportOptions& exp) {
  auto* export_cmd = app.add_subcommand("export", "write a finished run as an MCAP file (Foxglove)");
  export_cmd->add_option("run_dir", exp.run_dir, "run directory")->required();
  export_cmd->add_option("--mcap", exp.mcap, "output MCAP file")->required();
  export_cmd->add_option("--rate", exp.rate_hz, "samples per simulated second (every tick when >= 1/dt)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return export_cmd;
}

CLI::App* add_generate(CLI::App& app, cli::GenerateArgs& gen) {
  auto* gen_cmd = app.add_subcommand("generate", "write a valid scenario for a formation of N sheep (same options, same bytes)");
  gen_cmd->add_option("--sheep", gen.sheep, "number of sheep N, 3..400")->required();
  gen_cmd->add_option("--structure", gen.structure, "coleader or leader-follower")->capture_default_str();
  gen_cmd->add_option("--layout", gen.layout, "grid, ring or random")->capture_default_str();
  gen_cmd->add_option("--obstacles", gen.obstacles, "number of baffles K between start and goal, 0..20")
      ->capture_default_str();
  gen_cmd->add_option("--seed", gen.seed, "seed of the random layout and the obstacles, 0..2^64-1")
      ->capture_default_str();
  gen_cmd->add_option("--map", gen.map, "baffles (across the arena) or cluttered (random rectangles of several shapes)")
      ->capture_default_str();
  gen_cmd->add_option("--start", gen.start, "cluttered maps: where the formation starts: open, wall, corner or anywhere")
      ->capture_default_str();
  gen_cmd->add_option("--out", gen.out, "scenario file to write (default: standard output)");
  return gen_cmd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"herd: a formation of sheep, herded by a sheepdog, over Fast DDS"};
  app.require_subcommand(1);
  cli::RunOptions run;
  cli::KeysOptions keys;
  cli::SweepOptions sweep;
  cli::ViewOptions view;
  cli::ExportOptions exp;
  cli::GenerateArgs gen;
  std::string scenario;
  CLI::App* run_cmd = add_run(app, run);
  CLI::App* keys_cmd = add_keys(app, keys);
  CLI::App* sweep_cmd = add_sweep(app, sweep);
  CLI::App* view_cmd = add_view(app, view);
  CLI::App* export_cmd = add_export(app, exp);
  auto* plan_cmd = app.add_subcommand("plan", "print the sheepdog's plan as JSON");
  plan_cmd->add_option("scenario", scenario, "scenario YAML file")->required();
  auto* check_cmd = app.add_subcommand("check", "validate a scenario and its formation");
  check_cmd->add_option("scenario", scenario, "scenario YAML file")->required();

  CLI::App* gen_cmd = add_generate(app, gen);
  if (auto code = parse_command_line(app, argc, argv)) return *code;
  if (*run_cmd && run.scenario.empty() && run.resume.empty()) {
    std::fprintf(stderr, "run: a SCENARIO file is required (or --resume RUN_DIR)\n");
    return kExitBadInput;
  }
  if (*run_cmd) return cli::run(run);
  if (*sweep_cmd) return cli::sweep(sweep);
  if (*keys_cmd) return cli::keys(keys);
  if (*view_cmd) return cli::view(view);
  if (*export_cmd) return cli::export_run(exp);
  if (*plan_cmd) return cli::plan(scenario);
  if (*gen_cmd) return cli::generate(gen);
  return cli::check(scenario);
}
