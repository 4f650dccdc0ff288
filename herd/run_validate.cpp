// herd run, step 1: the options, scenario, resume checkpoint and fault plan, checked together.
#include "run_steps.hpp"

#include "paths.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/run_files.hpp"
#include "herd/sim_network.hpp"
#include "herd/strategy_registry.hpp"

#include <algorithm>
#include <filesystem>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {

// The scenario's bytes in the run directory, which herd run --resume RUN_DIR reads.
constexpr const char* kScenarioCopy = "scenario.yaml";

[[noreturn]] void bad(const std::string& message) { throw RunError(kExitBadInput, message); }

/// --resume RUN_DIR: the run directory, scenario and fault plan of the run, and its checkpoint.
void resolve_resume(RunOptions& o, std::optional<Checkpoint>& resume) {
  if (o.in_process) bad("--resume with --in-process: an in-process run writes no checkpoint");
  if (!o.out_dir.empty() && fs::path(o.out_dir) != fs::path(o.resume))
    bad("--out " + o.out_dir + " with --resume " + o.resume + ": a resumed run goes on in its own directory");
  o.out_dir = o.resume;
  if (o.scenario.empty()) o.scenario = (fs::path(o.resume) / kScenarioCopy).string();
  if (o.faults.empty() && fs::exists(fs::path(o.resume) / "fault_plan.yaml"))
    o.faults = (fs::path(o.resume) / "fault_plan.yaml").string();
  resume = read_checkpoint(checkpoint_path(o.resume));
  if (resume->scenario_hash != text_hash(read_text_file(o.scenario)))
    throw ScenarioError(checkpoint_path(o.resume), "scenario_hash",
                        "written for another scenario text ('" + resume->scenario + "') than " + o.scenario);
  spdlog::info("resuming {} from its checkpoint of tick {} (t={:.2f} s), run {}", o.resume, resume->tick, resume->t,
               resume->run_id);
}

/// The fault plan: a --faults file wins over the scenario's section. The supervisor cuts
/// processes off on the world's clock, which a cut-off world stops sending.
std::optional<FaultPlan> load_plan(const RunOptions& o, const Scenario& scenario) {
  std::optional<FaultPlan> plan;
  if (!o.faults.empty())
    plan = load_fault_file(o.faults, process_names(static_cast<int>(scenario.formation.ids.size())));
  else if (!scenario.def.faults.empty())
    plan = scenario.def.faults;
  if (plan)
    for (const PartitionFault& p : plan->partitions)
      for (const std::string& name : p.processes)
        if (name == "world")
          throw ScenarioError(o.faults.empty() ? o.scenario : o.faults, "faults.partitions",
                              "the world cannot be partitioned: its clock drives the fault schedule");
  return plan;
}

// Fast DDS 2.9.1 asserts in SecurityManager::encode_rtps_message (an empty receiving list) when
// secure clients talk through a discovery server, and aborts the process.
constexpr const char* kNoSecureServer =
    "Fast DDS 2.9's discovery server aborts on secure traffic, so secure runs discover by multicast";

void check_combinations(const ValidRun& v) {
  const RunOptions& o = v.o;
  if (v.secure && o.statistics) bad("--statistics with --secure: the permissions grant no Fast DDS statistics topic");
  if (v.transport.value == dds::kTransportShm && o.discovery == "server")
    bad("--discovery server with --transport shm: the server listens on UDP");
  if (v.transport.value == dds::kTransportShm && o.discovery == "star")
    bad("--discovery star with --transport shm: the hub listens on UDP");
  if (v.secure && o.discovery == "server") bad("--discovery server with --secure: " + std::string(kNoSecureServer));
  if (v.secure && o.in_process) bad("--in-process with --secure: an in-process run has no participant to secure");
  // No process boundary to inject a fault at, and no wall clock to tick on.
  const bool wire = v.plan && has_wire_faults(*v.plan), simulated = v.plan && has_simulated_links(*v.plan);
  if (o.in_process && ((wire && !o.faults.empty()) || o.mode == "realtime"))
    bad(std::string("--in-process runs in lockstep, with no faults but links in simulated time: drop ") +
        (o.mode == "realtime" ? "--mode realtime" : "--faults, or give its links clock: simulated"));
  if (simulated && (o.mode == "realtime" || (o.mode.empty() && v.scenario.def.simulation.mode == TimeMode::Realtime)))
    bad((o.faults.empty() ? o.scenario : o.faults) +
        ": faults.links[].clock: simulated links need lockstep mode (realtime ticks on the wall clock)");
  if (v.resume && v.resume->ledger.agents.size() != v.scenario.formation.ids.size() + 1)
    bad(checkpoint_path(o.out_dir) + ": positions: " + std::to_string(v.resume->ledger.agents.size()) + " bodies where " +
        o.scenario + " has " + std::to_string(v.scenario.formation.ids.size() + 1));
}

/// --external: every name an agent of the scenario, each once, and none the fault plan must
/// crash or partition (the supervisor cannot signal a process it did not start).
void check_external(const ValidRun& v) {
  const std::vector<std::string>& names = v.o.external;
  if (names.empty()) return;
  if (v.o.in_process) bad("--external with --in-process: an in-process run has no agent process to leave out");
  std::vector<std::string> known{"sheepdog"};
  for (int id : v.scenario.formation.ids) known.push_back(dds::agent_name(id));
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (std::find(known.begin(), known.end(), names[k]) == known.end())
      bad("--external: unknown agent '" + names[k] + "' in " + v.o.scenario + " (known: " + join_names(known) + ")");
    if (std::find(names.begin(), names.begin() + static_cast<long>(k), names[k]) != names.begin() + static_cast<long>(k))
      bad("--external: agent '" + names[k] + "' named twice (known: " + join_names(known) + ")");
  }
  if (!v.plan) return;
  auto external = [&](const std::string& p) { return std::find(names.begin(), names.end(), p) != names.end(); };
  for (const CrashFault& c : v.plan->crashes)
    if (external(c.process))
      bad("--external " + c.process + ": the fault plan crashes it, and herd run cannot end a process it did not start");
  for (const PartitionFault& p : v.plan->partitions)
    for (const std::string& name : p.processes)
      if (external(name))
        bad("--external " + name + ": the fault plan partitions it, and herd run cannot signal a process it did not start");
}

}  // namespace

namespace {

/// herd run --strategy NAME: the scenario's text with sheepdog.strategy set to NAME.
std::string scenario_text(const RunOptions& o) {
  const std::string text = read_text_file(o.scenario);
  if (o.strategy.empty()) return text;
  if (!o.resume.empty()) bad("--strategy with --resume: a resumed run keeps the strategy of its scenario.yaml");
  const std::vector<std::string> known = sheepdog_strategy_names();
  if (std::find(known.begin(), known.end(), o.strategy) == known.end())
    bad("--strategy: unknown sheepdog strategy '" + o.strategy + "' (known: " + join_names(known) + ")");
  return with_dog_strategy(text, o.scenario, o.strategy);
}

/// The scenario, with the options --resume resolves and the checkpoint it reads.
ValidRun load_inputs(RunOptions o) {
  std::optional<Checkpoint> resume;
  if (!o.resume.empty()) resolve_resume(o, resume);
  std::string text = scenario_text(o);
  Scenario scenario = build_scenario(parse_scenario(text, o.scenario));
  ValidRun v(std::move(o), std::move(scenario));
  v.scenario_text = std::move(text);
  v.resume = std::move(resume);
  v.plan = load_plan(v.o, v.scenario);  // in process too: its links in simulated time act there
  return v;
}

}  // namespace

ValidRun validate(const RunOptions& options, const RunEnvironment& env) {
  std::optional<ValidRun> loaded;
  try {
    loaded.emplace(load_inputs(options));
  } catch (const ScenarioError& e) {
    bad(e.what());
  }
  ValidRun& v = *loaded;
  if (!env.transport.empty() && env.transport != dds::kTransportUdp && env.transport != dds::kTransportShm)
    bad("HERD_TRANSPORT: '" + env.transport + "' is neither udp nor shm");
  v.secure = v.o.secure || !v.o.keys.empty();
  v.transport = v.o.in_process ? Choice{"none", "in-process"}
                               : choose_transport(v.o.transport, env.transport, v.sheep(), v.plan && has_wire_faults(*v.plan),
                                                  udp_needed_by(v.o));
  check_combinations(v);
  check_external(v);
  v.dir = v.o.out_dir.empty() ? fs::path(default_out_dir(v.scenario.def.name)) : fs::path(v.o.out_dir);
  return std::move(v);
}

}  // namespace herd::cli
