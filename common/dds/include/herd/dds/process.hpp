// Process plumbing every herd binary shares: exit codes, logging, domain id, signals, clocks.
#pragma once

#include "herd/exit_codes.hpp"

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <vector>
#include <optional>
#include <string>

// CLI11 costs each file that includes it several seconds of compile: only the files that build a
// command line include <CLI/CLI.hpp>.
namespace CLI {
class App;
}

namespace herd {

/// Options every DDS process takes: --domain, --log-level, --qos, --transport, --faults, --keys,
/// --run-id, --discovery, --static-endpoints, --hub.
struct CommonOptions {
  std::optional<int> domain;
  std::string log_level = "info";
  std::string qos;   ///< empty: $HERD_QOS, else "reliable"
  std::string transport;  ///< "udp" or "shm"; empty: $HERD_TRANSPORT, else "udp"
  std::string faults;  ///< fault plan file (empty: $HERD_FAULTS, else none)
  std::string keys;    ///< keystore directory of `herd keys` (empty: $HERD_KEYS, else no DDS Security)
  std::string run_id;  ///< the run to serve (`herd run` passes it); empty: the first one announced
  std::string discovery;         ///< "simple" or "static"; empty: $HERD_DISCOVERY, else simple
  std::string static_endpoints;  ///< static endpoint file; empty: $HERD_STATIC_ENDPOINTS
  std::string hub;  ///< "ADDRESS:PORT" of the world's participant (NodeOptions::hub); empty: $HERD_HUB
};

void add_common_options(CLI::App& app, CommonOptions& options);

/// Parses the command line into `app`'s options. Returns the exit status when the process ends
/// here: 0 after --help, kExitBadInput (2) after CLI11's message naming a bad or missing option;
/// nothing when the process goes on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

/// --domain, else $HERD_DOMAIN, else 0. Throws std::invalid_argument when out of [0, 199].
int resolve_domain(const CommonOptions& options);

namespace dds {
struct NodeOptions;
}

/// The participant the options (and environment) ask for: QoS set, UDP only, fault plan, whose
/// process names must be among `processes` (empty: any). Throws ScenarioError for a bad plan.
dds::NodeOptions resolve_node_options(const CommonOptions& options, const std::string& process,
                                      const std::vector<std::string>& processes = {});

/// spdlog's default logger named after the process, at the given level ("trace".."off").
/// Throws std::invalid_argument for an unknown level.
void setup_logging(const std::string& process, const std::string& level);

/// Routes each of `signals` to `handler` (sigaction, no flags).
void handle_signals(std::initializer_list<int> signals, void (*handler)(int));

/// SIGINT and SIGTERM set a flag instead of killing the process.
void install_stop_signals();
bool stop_requested();

/// A fresh random run id (hex): announcements, commands and notices carry it, so that the
/// processes of one run ignore every other run's.
std::string new_run_id();

/// Steady clock, nanoseconds.
std::int64_t now_ns();

/// Runs an agent's `body` and turns what it throws into one logged line and the documented exit
/// status: bad input (ScenarioError, std::invalid_argument) 2, anything else 3.
int exit_status_of(const std::function<int()>& body);

}  // namespace herd
