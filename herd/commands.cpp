// The subcommands of `herd`: run, plan, check. `herd run` is a pipeline of the steps in
// run_steps.hpp: validate, acquire, build the children, monitor, finish.
#include "commands.hpp"

#include "fault_scheduler.hpp"
#include "in_process.hpp"
#include "paths.hpp"
#include "run_participant.hpp"
#include "run_steps.hpp"
#include "supervisor.hpp"
#include "view/view_command.hpp"

#include "herd/dds/discovery_server.hpp"
#include "herd/dds/end_process.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/static_endpoints.hpp"
#include "herd/file_io.hpp"
#include "herd/plan_json.hpp"
#include "herd/scenario.hpp"
#include "herd/strategy_registry.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {

std::optional<Scenario> load_or_report(const std::string& path) {
  try {
    return load_scenario(path);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return std::nullopt;
  }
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

namespace {

// Fast DDS's own switch: every participant created with this in its environment publishes these
// statistics topics, which the project does not measure itself (retransmissions, heartbeats,
// acknowledgements, network and history latency per locator and endpoint).
constexpr const char* kStatisticsTopics =
    "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
    "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;RESENT_DATAS_TOPIC;"
    "HEARTBEAT_COUNT_TOPIC;ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
    "DISCOVERY_TOPIC;SAMPLE_DATAS_TOPIC;PHYSICAL_DATA_TOPIC";
constexpr const char* kDiscoveryVariable = "ROS_DISCOVERY_SERVER";

/// How the run's participants find each other. A discovery server's address reaches the children
/// through ROS_DISCOVERY_SERVER in their environment, which makes Fast DDS turn a participant
/// into a client of that server; the hub's through --hub. herd's own participants (the viewer's,
/// the fault scheduler's) get the same through their NodeOptions (own_options).
struct Discovery {
  std::unique_ptr<dds::DiscoveryServer> server;
  EnvChanges changes;  ///< for every child
  std::vector<std::string> args;  ///< for every child: --hub ADDRESS:PORT under the star
  std::string hub;               ///< the star's hub, the world's participant; empty otherwise
  std::string static_endpoints;  ///< under the star: the run's static endpoint file
  std::string discovery_server;  ///< the server herd's own participants are clients of
};

/// The star: the world's participant the hub on a free port, and (without DDS Security, which
/// static endpoints do not work with) every endpoint of the run declared in RUN_DIR's static
/// endpoint file, so that no endpoint discovery traffic converges on the world either.
void start_star(const ValidRun& v, const std::string& qos, Discovery& d) {
  d.hub = "127.0.0.1:" + std::to_string(dds::free_udp_port("127.0.0.1"));
  d.args = {"--hub", d.hub};
  if (v.secure) return;
  d.static_endpoints = (v.dir / "static_endpoints.xml").string();
  const auto& ids = v.scenario.formation.ids;
  dds::write_static_endpoints(d.static_endpoints, ids.empty() ? 0 : *std::max_element(ids.begin(), ids.end()), qos);
  d.args.insert(d.args.end(), {"--discovery", dds::kDiscoveryStatic, "--static-endpoints", d.static_endpoints});
}

Discovery start_discovery(const ValidRun& v, const RunEnvironment& env, int domain, const std::string& qos) {
  const bool external = !env.discovery_server.empty();
  const Choice c = choose_discovery(v.o.discovery, v.sheep(), v.secure, v.transport.value == dds::kTransportShm,
                                    external);
  Discovery d;
  if (c.value == "simple") {
    d.changes[kDiscoveryVariable] = std::nullopt;
    spdlog::info("discovery: simple, every participant announces itself by multicast ({})", c.why);
  } else if (c.value == "star") {
    d.changes[kDiscoveryVariable] = std::nullopt;
    start_star(v, qos, d);
    spdlog::info("discovery: star, every participant announces itself to the world at {} only, no multicast, {} ({})",
                 d.hub, d.static_endpoints.empty() ? "endpoints discovered" : "endpoints from " + d.static_endpoints,
                 c.why);
  } else if (c.value == "external") {
    d.discovery_server = env.discovery_server;
    spdlog::info("discovery: the servers at {} ({})", env.discovery_server, c.why);
  } else {
    d.server = std::make_unique<dds::DiscoveryServer>(domain);
    d.changes[kDiscoveryVariable] = d.server->locator();
    d.discovery_server = d.server->locator();
    spdlog::info("discovery: server at {} ({})", d.server->locator(), c.why);
  }
  if (v.o.statistics) d.changes["FASTDDS_STATISTICS"] = kStatisticsTopics;
  return d;
}

/// herd's own participants discover like the children: through the hub or the server.
dds::NodeOptions own_options(const Discovery& d, dds::NodeOptions o) {
  o.hub = d.hub;
  o.discovery_server = d.discovery_server;
  if (!d.static_endpoints.empty()) {
    o.discovery = dds::kDiscoveryStatic;
    o.static_endpoints = d.static_endpoints;
  }
  return o;
}

bool has_process_faults(const ValidRun& v) {
  return v.plan && (!v.plan->crashes.empty() || !v.plan->partitions.empty());
}

/// herd run's participant, discovering like the children, with the identity `supervisor` when
/// secure; it follows the world's clock only for a fault plan's crashes and partitions.
std::unique_ptr<RunParticipant> make_participant(const ValidRun& v, const Acquired& a, const Discovery& d) {
  dds::NodeOptions supervisor;
  supervisor.process = "supervisor";
  supervisor.keys = a.keys;
  supervisor.transport = v.transport.value;
  try {
    return std::make_unique<RunParticipant>(a.lease.domain(), own_options(d, supervisor), a.run_id,
                                            has_process_faults(v));
  } catch (const dds::DdsError& e) {
    if (a.keys.empty()) throw;
    throw dds::DdsError(std::string(e.what()) + " (the permissions in " + a.keys +
                        "/supervisor/ must let it read herd/control and herd/clock: herd keys makes such keys)");
  }
}

/// The fault plan's crashes and partitions, acted on by the supervisor on the world's clock.
std::unique_ptr<FaultScheduler> make_scheduler(const ValidRun& v, const Acquired& a, RunParticipant& herd,
                                               const std::vector<Child>& children) {
  if (!has_process_faults(v)) return nullptr;
  std::map<std::string, Child> templates;
  for (const Child& c : children) templates[c.name] = c;
  // Without --resume in the world's template: the scheduler adds it when it restarts the world.
  auto& argv = templates.at("world").argv;
  argv.erase(std::remove(argv.begin(), argv.end(), std::string("--resume")), argv.end());
  return std::make_unique<FaultScheduler>(*v.plan, herd, templates, a.run_id, v.resume ? v.resume->t : -1.0);
}

/// Stops what still runs, completes summary.json, draws and prints; returns the exit status.
int finish(const ValidRun& v, Supervisor& sup, const Outcome& out, const view::Viewer* viewer) {
  if (!out.failure.empty()) {
    sup.stop_all(3000);
  } else if (!sup.wait_all(5000)) {
    spdlog::warn("agents still running 5 s after the end; stopping them");
    sup.stop_all(2000);
  }
  if (out.end_heard_ns)
    spdlog::info("every process of the run ended {:.3f} s after the world announced the end",
                 (now_ns() - out.end_heard_ns) / 1e9);
  const nlohmann::json summary = complete_summary(v.dir, sup, out);
  if (v.o.plot && fs::exists(v.dir / "trajectory.csv")) draw_plot(v.dir);
  print_summary(summary, v.dir);
  if (!out.failure.empty()) std::fprintf(stderr, "herd run: %s\n", out.failure.c_str());
  if (viewer) keep_viewer_open(*viewer);
  return out.code;
}

/// Starts the children and watches them; any exception on the way is the run's failure.
/// `herd` is herd run's participant: it stays until the process ends (end_process).
Outcome start_and_monitor(const ValidRun& v, const Acquired& a, const Discovery& d, const ChildSetup& setup,
                          Supervisor& sup, std::unique_ptr<RunParticipant>& herd) {
  Outcome out;
  out.external = v.o.external;
  try {
    // Before the children: its start costs no CPU that their discovery needs, and it is there for
    // the world to find among the first.
    herd = make_participant(v, a, d);
    const std::vector<Child> children = build_children(v, a, setup);
    for (const Child& c : children) sup.start(c);
    spdlog::info("started the world, the sheepdog and {} sheep{} on domain {}{}, run {}{}; outputs in {}", v.sheep(),
                 v.o.external.empty() ? "" : " but the external " + join_names(v.o.external), a.lease.domain(), a.lease.chosen() ? " (free: no other herd run uses it)" : "", a.run_id,
                 a.keys.empty() ? "" : ", DDS Security with the keys in " + a.keys, v.dir.string());
    print_external(external_agents(v, a, setup), a.run_id);
    const std::unique_ptr<FaultScheduler> faults = make_scheduler(v, a, *herd, children);
    out = monitor(sup, faults.get(), herd->announced());
    out.external = v.o.external;
  } catch (const std::exception& e) {
    out.failure = std::string("herd run failed: ") + e.what();
    out.code = kExitRuntime;
    spdlog::error("{}", out.failure);
  }
  return out;
}

int run_processes(const ValidRun& v, const RunEnvironment& env) {
  // First: a port in use is bad input, said in one line before anything else happens.
  if (v.o.view)
    if (const int bad = check_run_viewer_port(v.o.view_port)) return bad;
  const Acquired a = acquire(v, env);
  const Choice qos = choose_qos(v.o.qos, env.qos, v.sheep(), loses_messages(v.plan));
  spdlog::info("qos: {} ({})", qos.value, qos.why);
  spdlog::info("transport: {} ({})", v.transport.value, v.transport.why);
  const Discovery d = start_discovery(v, env, a.lease.domain(), qos.value);
  ChildSetup setup{shared_args(v, a, qos.value), child_environment(env.variables, d.changes), exe_dir()};
  setup.shared_args.insert(setup.shared_args.end(), d.args.begin(), d.args.end());
  std::unique_ptr<view::Viewer> viewer;  // before any process starts: a port in use is bad input
  if (v.o.view) {
    dds::NodeOptions node;
    node.keys = a.keys;
    node.transport = v.transport.value;
    if (const int bad = open_run_viewer(a.lease.domain(), v.o.view_port, own_options(d, node), viewer)) return bad;
  }
  Supervisor sup;
  std::unique_ptr<RunParticipant> herd;
  const Outcome out = start_and_monitor(v, a, d, setup, sup, herd);
  // herd run's participant, the discovery server's and the viewer's are not deleted: an agent the
  // user started may still hear them leave, and remove them (end_process.hpp).
  end_process(finish(v, sup, out, viewer.get()));
}

/// --in-process: no process boundary to inject a fault at, and no wall clock to tick on.
int run_here(const ValidRun& v) {
  const bool simulated = v.plan && has_simulated_links(*v.plan);
  if (v.plan && has_wire_faults(*v.plan))
    spdlog::warn("{}: faults: the in-process run injects none on the wire (only links with clock: simulated act)",
                 v.o.faults.empty() ? v.o.scenario : v.o.faults);
  const char* env_qos = std::getenv("HERD_QOS");
  const std::string qos = !v.o.qos.empty() ? v.o.qos : env_qos ? env_qos : "reliable";
  const nlohmann::json summary =
      run_in_process(v.scenario, v.dir, simulated ? &*v.plan : nullptr, sim_delivery(qos));
  const int code = summary.value("exit_code", kExitRuntime);
  if (code == kExitRuntime) {
    std::fprintf(stderr, "error: %s\n", summary.value("failure", std::string("the run failed")).c_str());
    return code;
  }
  if (v.o.plot) draw_plot(v.dir);
  print_summary(summary, v.dir);
  return code;
}

/// The catch-all's end: one message, and a summary.json that says why where one can be written.
int fail(const fs::path& dir, int code, const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  // A summary already there is a finished run's (a resumed one): it stays as it is.
  if (code != kExitRuntime || !fs::is_directory(dir) || fs::exists(dir / "summary.json")) return code;
  try {
    Outcome out;
    out.failure = "herd run failed: " + message;
    complete_summary(dir, Supervisor{}, out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return code;
}

}  // namespace

int run(const RunOptions& options) {
  setup_logging("herd", "info");
  install_stop_signals();
  const RunEnvironment env = read_run_environment();
  // Read once above; from here on herd's own participants are told how to discover in their
  // NodeOptions, and Fast DDS must not turn them into clients of a server they were not given.
  unsetenv(kDiscoveryVariable);
  std::optional<ValidRun> v;
  try {
    v.emplace(validate(options, env));
  } catch (const RunError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.code();
  }
  try {
    return v->o.in_process ? run_here(*v) : run_processes(*v, env);
  } catch (const RunError& e) {
    return fail(v->dir, e.code(), e.what());
  } catch (const std::exception& e) {
    return fail(v->dir, kExitRuntime, e.what());
  }
}

}  // namespace herd::cli
