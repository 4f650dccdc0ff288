// The subcommands of `herd`: run, plan, check.
#include "commands.hpp"

#include "domain_lock.hpp"
#include "fault_scheduler.hpp"
#include "in_process.hpp"
#include "keys.hpp"
#include "paths.hpp"
#include "supervisor.hpp"
#include "view/view_command.hpp"

#include "herd/checkpoint.hpp"
#include "herd/dds/discovery_server.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/plan_json.hpp"
#include "herd/run_files.hpp"
#include "herd/scenario.hpp"
#include "herd/file_io.hpp"
#include "herd/strategy_registry.hpp"

#include <sys/resource.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {


// Fast DDS 2.9.1 asserts in SecurityManager::encode_rtps_message (an empty receiving list) when
// secure clients talk through a discovery server, and aborts the process.
constexpr const char* kNoSecureServer =
    "Fast DDS 2.9's discovery server aborts on secure traffic, so secure runs discover by multicast";

// The line the world writes to events.log as it starts ticking (world/world_app.cpp).
constexpr const char* kTickZeroEvent = "all agents present; tick 0";

// The scenario's bytes in the run directory, which herd run --resume RUN_DIR reads.
constexpr const char* kScenarioCopy = "scenario.yaml";

std::optional<Scenario> load_or_report(const std::string& path) {
  try {
    return load_scenario(path);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return std::nullopt;
  }
}


int world_exit_code(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  return kExitRuntime;
}

/// Adds what only the supervisor knows (peak RSS, a dead child) to the world's summary.json.
nlohmann::json complete_summary(const fs::path& dir, const Supervisor& sup, const std::string& failure,
                                const std::optional<Supervisor::Usage>& at_tick0) {
  nlohmann::json s = nlohmann::json::object();
  std::ifstream in(dir / "summary.json");
  if (in) s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded()) s = nlohmann::json::object();
  if (s.empty() && !failure.empty()) {
    // The world died before its summary: say what its files show, and why it ended.
    try {
      s = summary_from_files(dir.string(), failure);
      for (const auto& w : s.value("warnings", std::vector<std::string>{})) spdlog::warn("{}", w);
    } catch (const ScenarioError& e) {
      spdlog::warn("no summary from the run files: {}", e.what());
    }
  }
  nlohmann::json processes = nlohmann::json::object();
  double cpu_s = 0.0;
  long switches = 0;
  for (const auto& [name, c] : sup.children()) {
    processes[name] = {{"peak_rss_kb", c.peak_rss_kb}, {"cpu_s", c.cpu_s}, {"context_switches", c.context_switches},
                       {"ended", describe_status(c.status)}};
    cpu_s += c.cpu_s;
    switches += c.context_switches;
  }
  // herd itself: the supervisor, and the discovery server when it runs one.
  struct rusage self {};
  getrusage(RUSAGE_SELF, &self);
  const double herd_cpu_s = cpu_seconds(self);
  processes["herd"] = {{"peak_rss_kb", self.ru_maxrss}, {"cpu_s", herd_cpu_s},
                       {"context_switches", self.ru_nvcsw + self.ru_nivcsw}};
  s["processes"] = processes;
  s["cpu_s"] = cpu_s + herd_cpu_s;  // every process of the run, startup and shutdown included
  s["context_switches"] = switches + self.ru_nvcsw + self.ru_nivcsw;
  const double ticks = s.value("ticks", 0.0);
  if (at_tick0 && ticks > 0) {
    s["cpu_per_tick_ms"] = (s["cpu_s"].get<double>() - at_tick0->cpu_s) / ticks * 1e3;
    s["context_switches_per_tick"] = (s["context_switches"].get<long>() - at_tick0->context_switches) / ticks;
  }
  if (!failure.empty()) {
    s["failure"] = failure;
    s["exit_code"] = kExitRuntime;
    s["reached_goal"] = s.value("reached_goal", false);
    if (!s.contains("end_reason")) s["end_reason"] = failure;
  }
  std::ofstream out(dir / "summary.json.tmp");
  out << s.dump(2) << "\n";
  out.close();
  fs::rename(dir / "summary.json.tmp", dir / "summary.json");
  return s;
}

void print_summary(const nlohmann::json& s, const fs::path& dir) {
  auto num = [&s](const char* key) { return s.contains(key) && s[key].is_number() ? s[key].get<double>() : 0.0; };
  std::printf("\n== %s: %s ==\n", s.value("scenario", "?").c_str(), s.value("end_reason", "no summary").c_str());
  std::printf("reached goal      %s\n", s.value("reached_goal", false) ? "yes" : "no");
  std::printf("simulated time    %.2f s  (wall %.2f s, real-time factor %.1f)\n", num("sim_time_s"),
              num("wall_time_s"), num("real_time_factor"));
  std::printf("path / c_F / dog  %.2f m / %.2f m / %.2f m\n", num("path_length_m"), num("cf_travel_m"),
              num("dog_travel_m"));
  std::printf("distortion        max %.4f  mean %.4f\n", num("max_distortion"), num("mean_distortion"));
  std::printf("contacts          %.0f  (min clearance %.3f m, min sheep distance %.3f m)\n", num("contacts"),
              num("min_clearance_m"), num("min_sheep_distance_m"));
  if (s.contains("rtt_us"))
    std::printf("round trip        p50 %.0f us  p99 %.0f us  max %.0f us  (missed commands: %.0f)\n",
                s["rtt_us"].value("p50", 0.0), s["rtt_us"].value("p99", 0.0), s["rtt_us"].value("max", 0.0),
                num("commands_missed"));
  std::printf("outputs           %s\n", dir.c_str());
  if (fs::exists(dir / "trajectory.png")) std::printf("plot              %s\n", (dir / "trajectory.png").c_str());
}

void draw_plot(const fs::path& dir) {
  const fs::path script = share_file("plot_run.py");
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script.string() + "' '" + dir.string() + "'";
  if (std::system(cmd.c_str()) != 0) spdlog::warn("the plot could not be drawn ({})", cmd);
}

/// Why a size-based choice went the way it did: "auto: 36 >= 16 sheep".
std::string size_reason(int sheep) {
  return "auto: " + std::to_string(sheep) + (sheep >= kLargeFormationSheep ? " >= " : " < ") +
         std::to_string(kLargeFormationSheep) + " sheep";
}

/// Whether a fault plan loses messages on some link.
bool loses_messages(const std::optional<FaultPlan>& plan) {
  if (!plan) return false;
  for (const LinkFault& l : plan->links)
    if (l.loss.mean_loss() > 0.0) return true;
  return false;
}

/// The QoS set of the per-tick topics: --qos, else $HERD_QOS, else "reliable" under a plan that
/// loses messages (reliable_large repairs a loss only at its 100 ms heartbeat: 16 sheep at 5 %
/// loss ran at a real-time factor of 0.07 against 1.9), else the one for the formation's size
/// (config/herd_profiles.xml says why "reliable" does not scale).
std::string choose_qos(const std::string& requested, int sheep, bool lossy) {
  const char* env = std::getenv("HERD_QOS");
  std::string qos = requested, why = "--qos";
  if (qos.empty() && env && *env) {
    qos = env;
    why = "HERD_QOS";
  }
  if (qos.empty() && lossy && sheep >= kLargeFormationSheep) {
    qos = "reliable";
    why = "auto: the fault plan loses messages, which reliable_large repairs only at its 100 ms heartbeat";
  }
  if (qos.empty()) {
    qos = sheep >= kLargeFormationSheep ? "reliable_large" : "reliable";
    why = size_reason(sheep);
  }
  spdlog::info("qos: {} ({})", qos, why);
  return qos;
}

/// Chooses how the run's participants find each other, says so, and starts a discovery server
/// when that is the choice. Its address reaches every child through ROS_DISCOVERY_SERVER, which
/// makes Fast DDS turn a participant into a client of that server.
std::unique_ptr<dds::DiscoveryServer> start_discovery(const std::string& requested, int sheep, int domain,
                                                      bool secure, bool shm) {
  const char* env = std::getenv("ROS_DISCOVERY_SERVER");
  const bool external = env && *env;
  std::string mode = requested;
  std::string why = "--discovery " + requested;
  if (requested == "auto" && secure) {
    mode = "simple";
    why = "auto, secure: " + std::string(kNoSecureServer);
  } else if (requested == "auto" && shm) {
    mode = "simple";
    why = "auto, shared memory: the server listens on UDP";
  } else if (requested == "auto") {
    mode = external ? "external" : (sheep >= kLargeFormationSheep ? "server" : "simple");
    why = external ? "ROS_DISCOVERY_SERVER is set" : size_reason(sheep);
  }
  if (mode == "simple") {
    unsetenv("ROS_DISCOVERY_SERVER");
    spdlog::info("discovery: simple, every participant announces itself by multicast ({})", why);
    return nullptr;
  }
  if (mode == "external") {
    spdlog::info("discovery: the servers at {} ({})", env, why);
    return nullptr;
  }
  auto server = std::make_unique<dds::DiscoveryServer>(domain);
  setenv("ROS_DISCOVERY_SERVER", server->locator().c_str(), 1);
  spdlog::info("discovery: server at {} ({})", server->locator(), why);
  return server;
}

/// herd run --resume RUN_DIR: the run directory, scenario and fault plan of the run, and its
/// checkpoint (whose run id the new processes take). Bad input: exit 2 with one message.
int prepare_resume(RunOptions& o, std::optional<Checkpoint>& resume) {
  if (o.in_process) {
    std::fprintf(stderr, "error: --resume with --in-process: an in-process run writes no checkpoint\n");
    return kExitBadInput;
  }
  if (!o.out_dir.empty() && fs::path(o.out_dir) != fs::path(o.resume)) {
    std::fprintf(stderr, "error: --out %s with --resume %s: a resumed run goes on in its own directory\n",
                 o.out_dir.c_str(), o.resume.c_str());
    return kExitBadInput;
  }
  o.out_dir = o.resume;
  if (o.scenario.empty()) o.scenario = (fs::path(o.resume) / kScenarioCopy).string();
  if (o.faults.empty() && fs::exists(fs::path(o.resume) / "fault_plan.yaml"))
    o.faults = (fs::path(o.resume) / "fault_plan.yaml").string();
  try {
    resume = read_checkpoint(checkpoint_path(o.resume));
    if (resume->scenario_hash != text_hash(read_text_file(o.scenario)))
      throw ScenarioError(checkpoint_path(o.resume), "scenario_hash",
                          "written for another scenario text ('" + resume->scenario + "') than " + o.scenario);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  spdlog::info("resuming {} from its checkpoint of tick {} (t={:.2f} s), run {}", o.resume, resume->tick, resume->t,
               resume->run_id);
  return 0;
}

// herd run --strategy NAME: the scenario with the override goes into RUN_DIR/scenario.yaml, and
// that file is what the world reads and announces, so every process and the summary agree.
int apply_strategy(RunOptions& o, const fs::path& dir, std::optional<Scenario>& scenario) {
  if (o.strategy.empty()) return 0;
  const std::vector<std::string> known = sheepdog_strategy_names();
  if (std::find(known.begin(), known.end(), o.strategy) == known.end()) {
    std::fprintf(stderr, "error: --strategy: unknown sheepdog strategy '%s' (known: %s)\n", o.strategy.c_str(),
                 join_names(known).c_str());
    return kExitBadInput;
  }
  if (!o.resume.empty()) {
    std::fprintf(stderr, "error: --strategy with --resume: a resumed run keeps the strategy of its scenario.yaml\n");
    return kExitBadInput;
  }
  try {
    const fs::path copy = dir / kScenarioCopy;
    write_file_atomic(copy.string(), with_dog_strategy(read_text_file(o.scenario), o.scenario, o.strategy));
    o.scenario = copy.string();
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntime;
  }
  scenario = load_or_report(o.scenario);
  return scenario ? 0 : kExitBadInput;
}

}  // namespace

int plan(const std::string& path) {
  const auto s = load_or_report(path);
  if (!s) return kExitBadInput;
  nlohmann::json j = plan_json(*s);
  j["strategy"] = s->def.dog_strategy;
  std::cout << j.dump(2) << "\n";
  return 0;
}

int check(const std::string& path) {
  const auto s = load_or_report(path);
  if (!s) return kExitBadInput;
  const Formation& f = s->formation;
  std::printf("%s: scenario '%s' is valid\n", path.c_str(), s->def.name.c_str());
  std::printf("structure   %s, %zu sheep, %zu edges (2N-3 = %zu), minimally persistent\n", to_string(f.structure),
              f.ids.size(), f.edges.size(), 2 * f.ids.size() - 3);
  for (std::size_t k = 0; k < f.ids.size(); ++k) {
    std::printf("  sheep %d: %-14s ->", f.ids[k], to_string(f.roles[k]));
    for (const Edge& e : f.out_edges(f.ids[k])) std::printf(" %d (d = %.3f m)", e.to, e.d);
    std::printf("\n");
  }
  std::printf("strategy    %s (known: %s)\n", s->def.dog_strategy.c_str(), join_names(sheepdog_strategy_names()).c_str());
  std::printf("R_F         %.4f m\n", f.R_F);
  std::printf("eps         %.2f m\n", s->eps);
  std::printf("path        %zu cells, %.2f m, %zu waypoints\n", s->plan.path.size(), s->plan.path_length_m,
              s->plan.waypoints.size());
  for (const std::string& w : f.warnings) std::printf("warning     %s\n", w.c_str());
  return 0;
}

int run(const RunOptions& options) {
  setup_logging("herd", "info");
  install_stop_signals();
  RunOptions o = options;
  std::optional<Checkpoint> resume;
  if (!o.resume.empty()) {
    if (const int bad = prepare_resume(o, resume)) return bad;
  }
  auto scenario = load_or_report(o.scenario);
  if (!scenario) return kExitBadInput;
  if (resume && resume->agents.size() != scenario->formation.ids.size() + 1) {
    std::fprintf(stderr, "error: %s: positions: %zu bodies where %s has %zu\n", checkpoint_path(o.out_dir).c_str(),
                 resume->agents.size(), o.scenario.c_str(), scenario->formation.ids.size() + 1);
    return kExitBadInput;
  }
  const bool secure = o.secure || !o.keys.empty();
  if (secure && o.statistics) {
    std::fprintf(stderr, "error: --statistics with --secure: the permissions grant no Fast DDS statistics topic\n");
    return kExitBadInput;
  }
  const char* env_transport = std::getenv("HERD_TRANSPORT");
  const bool shm = (!o.transport.empty() ? o.transport : std::string(env_transport ? env_transport : "")) == dds::kTransportShm &&
                   o.faults.empty() && scenario->def.faults.empty();
  if (shm && o.discovery == "server") {
    std::fprintf(stderr, "error: --discovery server with --transport shm: the server listens on UDP\n");
    return kExitBadInput;
  }
  if (secure && o.discovery == "server") {
    std::fprintf(stderr, "error: --discovery server with --secure: %s\n", kNoSecureServer);
    return kExitBadInput;
  }
  if (secure && o.in_process) {
    std::fprintf(stderr, "error: --in-process with --secure: an in-process run has no participant to secure\n");
    return kExitBadInput;
  }
  const fs::path dir = o.out_dir.empty() ? default_out_dir(scenario->def.name) : o.out_dir;
  std::error_code ec;
  fs::create_directories(dir / "logs", ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return kExitRuntime;
  }
  if (const int bad = apply_strategy(o, dir, scenario)) return bad;

  if (o.in_process) {
    // No process boundary to inject a fault at, and no wall clock to tick on.
    if (!o.faults.empty() || o.mode == "realtime") {
      std::fprintf(stderr, "error: --in-process runs in lockstep without faults: drop %s\n",
                   o.faults.empty() ? "--mode realtime" : "--faults");
      return kExitBadInput;
    }
    if (!scenario->def.faults.empty())
      spdlog::warn("{}: faults: the in-process run injects none", o.scenario);
    try {
      const nlohmann::json summary = run_in_process(*scenario, dir);
      if (o.plot) draw_plot(dir);
      print_summary(summary, dir);
      return summary.value("exit_code", kExitRuntime);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitRuntime;
    }
  }

  // The domain is this run's alone while it lasts (domain_lock.hpp): --domain or $HERD_DOMAIN if
  // given, else a free one.
  DomainLease lease;
  try {
    std::optional<int> requested = o.domain;
    if (!requested && std::getenv("HERD_DOMAIN")) requested = resolve_domain(CommonOptions{});
    lease = lease_domain(requested);
  } catch (const DomainBusy& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntime;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  const int domain = lease.domain();
  const std::string run_id = resume ? resume->run_id : new_run_id();
  // The fault plan: a --faults file wins over the scenario's section. Every process gets the
  // same file, so that each applies the rules for the links that end at it.
  std::optional<FaultPlan> plan;
  try {
    const auto names = process_names(static_cast<int>(scenario->formation.ids.size()));
    if (!o.faults.empty()) {
      plan = load_fault_file(o.faults, names);
    } else if (!scenario->def.faults.empty()) {
      plan = scenario->def.faults;
    }
    // The supervisor cuts processes off on the world's clock, which a cut-off world stops sending.
    if (plan)
      for (const PartitionFault& p : plan->partitions)
        for (const std::string& name : p.processes)
          if (name == "world")
            throw ScenarioError(o.faults.empty() ? o.scenario : o.faults, "faults.partitions",
                                "the world cannot be partitioned: its clock drives the fault schedule");
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  if (o.view)
    if (const int bad = check_run_viewer_port(o.view_port)) return bad;
  std::string keys;
  if (secure) {
    try {
      keys = run_keystore(*scenario, o.keys, dir.string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitRuntime;
    }
  }
  if (!resume) {
    // The scenario as the world reads it, for herd run --resume RUN_DIR (whose checkpoint holds
    // the hash of these bytes).
    const std::string text = read_text_file(o.scenario);
    std::ofstream(dir / kScenarioCopy, std::ios::binary) << text;
  }
  std::vector<std::string> shared{"--domain", std::to_string(domain), "--run-id", run_id};
  if (secure) shared.insert(shared.end(), {"--keys", keys});
  shared.insert(shared.end(), {"--qos", choose_qos(o.qos, static_cast<int>(scenario->formation.ids.size()),
                                                 loses_messages(plan))});
  if (!o.transport.empty()) shared.insert(shared.end(), {"--transport", o.transport});
  if (plan) {
    const fs::path file = dir / "fault_plan.yaml";  // the plan in force; never the input file itself
    std::ofstream(file) << to_yaml(*plan);
    shared.insert(shared.end(), {"--faults", file.string()});
  }
  auto with_shared = [&shared](std::vector<std::string> argv) {
    argv.insert(argv.end(), shared.begin(), shared.end());
    return argv;
  };

  if (o.statistics) {
    // Fast DDS's own switch: every participant created with this in its environment publishes
    // these statistics topics, which the project does not measure itself (retransmissions,
    // heartbeats, acknowledgements, network and history latency per locator and endpoint).
    setenv("FASTDDS_STATISTICS",
           "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
           "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;RESENT_DATAS_TOPIC;"
           "HEARTBEAT_COUNT_TOPIC;ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
           "DISCOVERY_TOPIC;SAMPLE_DATAS_TOPIC;PHYSICAL_DATA_TOPIC",
           1);
  }
  std::unique_ptr<dds::DiscoveryServer> discovery_server;
  try {
    discovery_server =
        start_discovery(o.discovery, static_cast<int>(scenario->formation.ids.size()), domain, secure, shm);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntime;
  }
  // After the discovery server: the viewer's participant is one of its clients.
  std::unique_ptr<view::Viewer> viewer;  // before any process starts: a port in use is bad input
  if (o.view)
    if (const int bad = open_run_viewer(domain, o.view_port, keys, viewer)) return bad;
  const fs::path bin = exe_dir();
  Supervisor sup;
  std::map<std::string, Child> templates;
  try {
    std::vector<std::string> world{(bin / "herd-world").string(), "--scenario", o.scenario, "--out",
                                   dir.string(), "--log-level", o.log_level,
                                   "--startup-timeout", std::to_string(o.startup_timeout_s)};
    if (!o.mode.empty()) world.insert(world.end(), {"--mode", o.mode});
    if (!o.miss_policy.empty()) world.insert(world.end(), {"--miss-policy", o.miss_policy});
    if (resume) world.push_back("--resume");
    std::vector<Child> children{{"world", with_shared(world), ""},
                                {"sheepdog",
                                 with_shared({(bin / "herd-sheepdog").string(), "--log-level", o.agent_log_level}),
                                 (dir / "logs" / "sheepdog.log").string()}};
    for (int id : scenario->formation.ids) {
      const std::string name = dds::agent_name(id);
      children.push_back({name,
                          with_shared({(bin / "herd-sheep").string(), "--id", std::to_string(id), "--log-level",
                                       o.agent_log_level}),
                          (dir / "logs" / (name + ".log")).string()});
    }
    if (resume)  // the logs of the worlds before stay
      for (Child& c : children)
        if (!c.log_file.empty())
          c.log_file = c.log_file.substr(0, c.log_file.size() - 4) + ".resume" + std::to_string(resume->resumes + 1) + ".log";
    for (const Child& c : children) {
      templates[c.name] = c;
      sup.start(c);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    sup.stop_all(2000);
    return kExitRuntime;
  }
  spdlog::info("started the world, the sheepdog and {} sheep on domain {}{}, run {}{}; outputs in {}",
               scenario->formation.ids.size(), domain, lease.chosen() ? " (free: no other herd run uses it)" : "",
               run_id, secure ? ", DDS Security with the keys in " + keys : "", dir.string());

  std::unique_ptr<FaultScheduler> faults;
  if (plan && (!plan->crashes.empty() || !plan->partitions.empty())) {
    dds::NodeOptions supervisor;
    supervisor.process = "supervisor";
    supervisor.keys = keys;
    // Without --resume in the world's template: the scheduler adds it when it restarts the world.
    auto world = templates.find("world");
    auto& argv = world->second.argv;
    argv.erase(std::remove(argv.begin(), argv.end(), std::string("--resume")), argv.end());
    faults = std::make_unique<FaultScheduler>(*plan, domain, templates, supervisor, run_id,
                                              resume ? resume->t : -1.0);
  }

  int code = kExitRuntime;
  std::string failure;
  bool world_done = false;
  // What the processes have used when ticking starts: the run's cost per tick leaves startup out.
  std::optional<Supervisor::Usage> at_tick0;
  std::ifstream events;
  std::string events_line;
  while (!world_done) {
    const bool faults_ahead = faults && faults->poll(sup);
    if (!at_tick0) {
      if (!events.is_open()) events.open(dir / "events.log");
      while (events.is_open() && std::getline(events, events_line))
        if (events_line.find(kTickZeroEvent) != std::string::npos) at_tick0 = sup.usage_now();
      events.clear();  // at the end of what is written so far; the next read goes on from here
    }
    if (stop_requested()) {
      failure = "stopped by a signal";
      spdlog::warn("stopping every process");
      break;
    }
    for (const Child& c : sup.reap()) {
      if (c.name == "world" && faults && faults->planned_death(c.name)) {
        spdlog::info("the world ended as the fault plan says ({}); it goes on from its checkpoint", describe_status(c.status));
      } else if (c.name == "world") {
        world_done = true;
        code = world_exit_code(c.status);
        if (!WIFEXITED(c.status)) failure = "the world died: " + describe_status(c.status);
      } else if (faults && faults->planned_death(c.name) && !(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
        spdlog::info("{} ended as the fault plan says: {}", c.name, describe_status(c.status));
      } else if (failure.empty() && !(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
        // Status 0 is an agent that saw the world's end announcement before the world exited.
        failure = c.name + " died: " + describe_status(c.status);
        spdlog::error("{}", failure);
      }
    }
    if (!failure.empty()) break;
    // Faults act on the simulated clock, which runs fast in lockstep: look often while any is ahead.
    std::this_thread::sleep_for(std::chrono::milliseconds(faults_ahead ? 1 : 20));
  }
  if (!failure.empty()) {
    sup.stop_all(3000);
    code = kExitRuntime;
  } else if (!sup.wait_all(5000)) {
    spdlog::warn("agents still running 5 s after the end; stopping them");
    sup.stop_all(2000);
  }

  const nlohmann::json summary = complete_summary(dir, sup, failure, at_tick0);
  if (o.plot && fs::exists(dir / "trajectory.csv")) draw_plot(dir);
  print_summary(summary, dir);
  if (!failure.empty()) std::fprintf(stderr, "herd run: %s\n", failure.c_str());
  if (viewer) keep_viewer_open(*viewer);
  return code;
}

}  // namespace herd::cli
