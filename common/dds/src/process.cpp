// Process plumbing every herd binary shares: exit codes, logging, domain id, signals, clocks, the end.
#include "herd/dds/process.hpp"
#include "herd/dds/end_process.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/node.hpp"
#include "herd/scenario.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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

namespace {

/// The Fast DDS shared-memory files this process owns, from the lock files it holds open in
/// /dev/shm: a segment's (fastrtps_<16 hex digits>_el, held as long as the segment lives) and
/// its listening ports' (fastrtps_port<N>_el, one listener each). A port that every participant
/// of the domain shares (its lock ends in _sl) is not this process's alone and stays.
std::vector<std::string> own_shm_files() {
  namespace fs = std::filesystem;
  const std::string dir = "/dev/shm/", prefix = "fastrtps_", port = "port", suffix = "_el";
  std::vector<std::string> files;
  std::error_code ec;
  for (const fs::directory_entry& fd : fs::directory_iterator("/proc/self/fd", ec)) {
    std::error_code link;
    const std::string target = fs::read_symlink(fd.path(), link).string();
    if (link || target.size() <= dir.size() + prefix.size() + suffix.size() ||
        target.rfind(dir + prefix, 0) != 0 || target.compare(target.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string name = target.substr(dir.size(), target.size() - dir.size() - suffix.size());
    const std::string id = name.substr(prefix.size());
    if (id.size() == 16 && id.find_first_not_of("0123456789abcdef") == std::string::npos) {
      files.insert(files.end(), {dir + name, target});
    } else if (id.rfind(port, 0) == 0 && id.size() > port.size() &&
               id.find_first_not_of("0123456789", port.size()) == std::string::npos) {
      files.insert(files.end(), {dir + name, target, dir + "sem." + name + "_mutex"});
    }
  }
  return files;
}

}  // namespace

void end_process(int status) {
  // Peers that mapped a file keep their mapping; the names go, as Fast DDS removes them when a
  // participant is deleted.
  for (const std::string& file : own_shm_files())
    if (::unlink(file.c_str()) != 0 && errno != ENOENT)
      spdlog::warn("could not remove the shared-memory file {}: {}", file, std::strerror(errno));
  // Flushed, not shut down: a DDS thread may still log until _Exit, and spdlog::shutdown() would
  // take the logger away under it.
  spdlog::apply_all([](const std::shared_ptr<spdlog::logger>& l) { l->flush(); });
  std::fflush(nullptr);
  std::_Exit(status);
}

}  // namespace herd
