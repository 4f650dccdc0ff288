// Process plumbing every herd binary shares: exit codes, logging, domain id, signals, clocks.
#include "herd/dds/process.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/node.hpp"
#include "herd/scenario.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <random>
#include <sstream>
#include <stdexcept>

namespace herd {

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--domain", options.domain, "DDS domain id (default: $HERD_DOMAIN, else 0)")
      ->check(CLI::Range(0, 199));
  app.add_option("--log-level", options.log_level,
                 "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app.add_option("--qos", options.qos,
                 "QoS set of the per-tick topics in the profiles file: reliable, reliable_large or "
                 "best_effort (default: $HERD_QOS, else reliable; herd run passes its choice)");
  app.add_option("--transport", options.transport,
                 "udp (default; one host or many) or shm (shared memory, one host, no fault plan) "
                 "(default: $HERD_TRANSPORT, else udp)")
      ->check(CLI::IsMember({dds::kTransportUdp, dds::kTransportShm}));
  // Kept for scripts written when shared memory was the default.
  app.add_flag_callback("--udp", [&options] { options.transport = dds::kTransportUdp; }, "same as --transport udp");
  app.add_option("--faults", options.faults,
                 "fault plan file: message faults act in this process's transport (also: HERD_FAULTS)");
  app.add_option("--keys", options.keys,
                 "keystore directory made by `herd keys`: DDS Security with the identity DIR/<process>/ "
                 "(also: HERD_KEYS)");
  app.add_option("--run-id", options.run_id, "serve only this run (herd run passes it; without it: the one run announced on the domain)");
  app.add_option("--discovery", options.discovery,
                 "simple (default) or static: participants found as with simple, their endpoints read "
                 "from --static-endpoints instead of discovered (default: $HERD_DISCOVERY, else simple)")
      ->check(CLI::IsMember({dds::kDiscoverySimple, dds::kDiscoveryStatic}));
  app.add_option("--static-endpoints", options.static_endpoints,
                 "the run's static endpoint file (herd-static-endpoints writes it; also: $HERD_STATIC_ENDPOINTS)");
  app.add_option("--hub", options.hub,
                 "HOST:PORT where the world's participant listens (a name is resolved at start): participants are "
                 "found as a unicast star around it, multicast off; the world listens there, every other "
                 "process announces itself there only (herd run passes it from 64 sheep; also: $HERD_HUB)");
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, or the message naming the option
    return code == 0 ? 0 : kExitBadInput;
  }
  return std::nullopt;
}

dds::NodeOptions resolve_node_options(const CommonOptions& options, const std::string& process,
                                      const std::vector<std::string>& processes) {
  dds::NodeOptions n;
  const char* qos = std::getenv("HERD_QOS");
  n.qos = !options.qos.empty() ? options.qos : (qos && *qos ? qos : "reliable");
  const char* transport = std::getenv("HERD_TRANSPORT");
  n.transport = !options.transport.empty() ? options.transport : (transport && *transport ? transport : dds::kTransportUdp);
  if (n.transport != dds::kTransportUdp && n.transport != dds::kTransportShm)
    throw std::invalid_argument("HERD_TRANSPORT: '" + n.transport + "' is neither udp nor shm");
  const char* env_faults = std::getenv("HERD_FAULTS");
  const std::string file = !options.faults.empty() ? options.faults : (env_faults ? env_faults : "");
  // An agent does not know the scenario yet: it accepts any sheep number, and the world and
  // herd run check the names against the scenario.
  if (!file.empty()) n.faults = load_fault_file(file, processes.empty() ? process_names(999) : processes);
  n.process = process;
  const char* keys = std::getenv("HERD_KEYS");
  n.keys = !options.keys.empty() ? options.keys : (keys ? keys : "");
  const char* discovery = std::getenv("HERD_DISCOVERY");
  n.discovery = !options.discovery.empty() ? options.discovery : (discovery && *discovery ? discovery : dds::kDiscoverySimple);
  if (n.discovery != dds::kDiscoverySimple && n.discovery != dds::kDiscoveryStatic)
    throw std::invalid_argument("HERD_DISCOVERY: '" + n.discovery + "' is neither simple nor static");
  const char* endpoints = std::getenv("HERD_STATIC_ENDPOINTS");
  n.static_endpoints = !options.static_endpoints.empty() ? options.static_endpoints : (endpoints ? endpoints : "");
  const char* hub = std::getenv("HERD_HUB");
  n.hub = !options.hub.empty() ? options.hub : (hub ? hub : "");
  return n;
}

int resolve_domain(const CommonOptions& options) {
  if (options.domain) return *options.domain;
  const char* env = std::getenv("HERD_DOMAIN");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long d = std::strtol(env, &end, 10);
  if (*end != '\0' || d < 0 || d > 199)
    throw std::invalid_argument(std::string("HERD_DOMAIN: '") + env +
                                "' is not a domain id in [0, 199]");
  return static_cast<int>(d);
}

void setup_logging(const std::string& process, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off")
    throw std::invalid_argument("--log-level: unknown level '" + level + "'");
  auto logger = spdlog::stderr_color_mt(process);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(lvl);
}

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }
}  // namespace

void handle_signals(std::initializer_list<int> signals, void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  for (int s : signals) sigaction(s, &sa, nullptr);
}

void install_stop_signals() { handle_signals({SIGINT, SIGTERM}, on_stop_signal); }

bool stop_requested() { return g_stop.load(); }

std::string new_run_id() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex << rd() << rd();
  return s.str();
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int exit_status_of(const std::function<int()>& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntime;
  }
}

}  // namespace herd
