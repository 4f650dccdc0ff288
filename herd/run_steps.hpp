// The steps of `herd run`: validate, acquire, build the children, monitor them, finish.
#pragma once

#include "commands.hpp"
#include "domain_lock.hpp"
#include "run_participant.hpp"
#include "supervisor.hpp"

#include "herd/checkpoint.hpp"
#include "herd/dds/process.hpp"
#include "herd/fault_plan.hpp"
#include "herd/scenario.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace herd::cli {

/// A step that cannot go on: `code` is herd run's exit status, what() the one message to print.
class RunError : public std::runtime_error {
 public:
  RunError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// What herd run takes from its own environment, read in one place (read_run_environment).
struct RunEnvironment {
  std::string qos;               ///< $HERD_QOS
  std::string transport;         ///< $HERD_TRANSPORT
  bool domain_set = false;       ///< $HERD_DOMAIN is set (resolve_domain reads it)
  std::string discovery_server;  ///< $ROS_DISCOVERY_SERVER: external servers
  std::vector<std::string> variables;  ///< every "NAME=VALUE", the base of each child's environment
};
RunEnvironment read_run_environment();

/// A choice herd run makes and logs, with the reason it gives.
struct Choice {
  std::string value;
  std::string why;
};

/// Step 1, validate: the options, scenario, resume checkpoint and fault plan, checked together.
struct ValidRun {
  ValidRun(RunOptions options, Scenario s) : o(std::move(options)), scenario(std::move(s)) {}
  RunOptions o;  ///< with --resume resolved (RUN_DIR, its scenario copy, its fault plan)
  Scenario scenario;
  std::string scenario_text;  ///< the bytes every world reads: the file's, or with --strategy applied
  std::optional<Checkpoint> resume;
  std::optional<FaultPlan> plan;
  bool secure = false;
  Choice transport;  ///< udp or shm
  std::filesystem::path dir;
  int sheep() const { return static_cast<int>(scenario.formation.ids.size()); }
};
/// Throws RunError(kExitBadInput) with one message naming the file, the field and the problem.
ValidRun validate(const RunOptions& options, const RunEnvironment& env);

/// --transport, else $HERD_TRANSPORT, else auto: shared memory for a run on this one host below
/// kLargeFormationSheep sheep, without a fault plan and without a reason for UDP, UDP otherwise (a
/// plan's fault transport sits on UDP, a large formation's shared-memory segments grow with every
/// reader). `needs_udp` is such a reason, or empty: an agent the user starts may run in another
/// container or on another host; a discovery server or the star's hub listens on UDP.
Choice choose_transport(const std::string& requested, const std::string& env, int sheep, bool has_plan,
                        const std::string& needs_udp = "");
/// Why the run's other flags need UDP (the needs_udp of choose_transport), or "".
std::string udp_needed_by(const RunOptions& o);
/// The QoS set of the per-tick topics, and why.
Choice choose_qos(const std::string& requested, const std::string& env, int sheep, bool lossy);
/// Whether a fault plan loses messages on some link.
bool loses_messages(const std::optional<FaultPlan>& plan);
/// How the participants discover each other: simple, server, star or external, and why.
Choice choose_discovery(const std::string& requested, int sheep, bool secure, bool shm, bool external);

/// Step 2, acquire: the domain lease, the run id, the keys and the run directory's own files.
struct Acquired {
  DomainLease lease;
  std::string run_id;
  std::string keys;           ///< keystore directory; empty without DDS Security
  std::string scenario_file;  ///< RUN_DIR/scenario.yaml: what every world reads, restarts too
  std::string fault_file;     ///< RUN_DIR/fault_plan.yaml, the plan in force; empty without one
};
/// Throws RunError, WriteError.
Acquired acquire(const ValidRun& run, const RunEnvironment& env);

/// Step 3, build the children: argv and an explicit environment for every process of the run.
/// `env_changes`: a value sets the variable, nullopt removes it.
using EnvChanges = std::map<std::string, std::optional<std::string>>;
std::vector<std::string> child_environment(const std::vector<std::string>& base, const EnvChanges& changes);
/// What every child gets besides its own argv: the shared flags and its environment.
struct ChildSetup {
  std::vector<std::string> shared_args;
  std::vector<std::string> env;
  std::filesystem::path bin;  ///< the directory of the herd binaries
};
std::vector<std::string> shared_args(const ValidRun& run, const Acquired& acquired, const std::string& qos);
/// The world first, then the sheepdog and one sheep per id, but for the --external agents.
std::vector<Child> build_children(const ValidRun& run, const Acquired& acquired, const ChildSetup& setup);
/// What herd run would start for each --external agent: the argv and environment to print.
std::vector<Child> external_agents(const ValidRun& run, const Acquired& acquired, const ChildSetup& setup);
/// One line of shell that starts `agent`: the variables of its environment that herd's binaries
/// read (`shown`, when set there) before its argv, each word quoted where the shell needs it.
std::string shell_command(const Child& agent, const std::vector<std::string>& shown);
/// Prints (stdout) and logs the command of each --external agent.
void print_external(const std::vector<Child>& agents, const std::string& run_id);

/// Step 4, monitor: what the watch loop learnt.
struct Outcome {
  int code = kExitRuntime;
  std::string failure;  ///< empty: the world ended on its own
  std::optional<Supervisor::Usage> at_tick_start;  ///< usage when ticking started
  std::vector<std::string> external;  ///< agents the user started (--external): no usage known
  /// Agents that died after the world announced the end: "sheep-11: killed by signal 6 (Aborted)".
  std::vector<std::string> died_after_end;
  /// Agents that ended, with any status, before the world announced the end (and not by the
  /// fault plan): "sheep-2: exit status 0".
  std::vector<std::string> ended_early;
};

/// What one ended child means for the run. `planned`: the fault plan ended it. `announced`: the
/// world's end as it announced it on herd/control, if it did.
struct Verdict {
  bool world_done = false;
  int code = kExitRuntime;
  std::string failure;  ///< empty: no failure
  std::string note;     ///< a planned end, for the log
  std::string after_end;  ///< an agent that died after the world announced the end: how
  std::string ended_early;  ///< an agent that ended before the world announced the end: how
};
Verdict judge_exit(const Child& child, bool planned, bool world_restarts,
                   const std::optional<AnnouncedEnd>& announced = std::nullopt);
class FaultScheduler;
/// Watches until the world ends, a process dies unplanned, or a signal stops the run. `world`:
/// what the world announces (the usage at its RUN_TICKING is the base of the cost per tick).
Outcome monitor(Supervisor& sup, FaultScheduler* faults, const RunAnnouncements& world);

/// Step 5, finish: summary.json completed with what only the supervisor knows (peak RSS, CPU of
/// every incarnation, a dead child, why the run failed), written atomically. Throws WriteError.
nlohmann::json complete_summary(const std::filesystem::path& dir, const Supervisor& sup, const Outcome& outcome);
/// The run directory's summary.json as an object (empty when missing or unreadable).
nlohmann::json read_summary_file(const std::filesystem::path& dir);
void print_summary(const nlohmann::json& summary, const std::filesystem::path& dir);
void draw_plot(const std::filesystem::path& dir);

}  // namespace herd::cli
