// Starts the world and agent processes, watches them, and leaves none behind.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

namespace herd::cli {

/// Child::status of a child that ended without a status (its wait_error says why): neither a
/// clean exit nor any exit status, for exited_cleanly and the macros of <sys/wait.h> alike.
constexpr int kStatusUnknown = -1;

struct Child {
  std::string name;               ///< "world", "sheepdog", "sheep-3"
  std::vector<std::string> argv;  ///< argv[0] is the executable path
  std::string log_file;           ///< empty: inherit this process's stdout/stderr
  /// The child's whole environment, "NAME=VALUE" each; empty: this process's own. herd run
  /// configures a child here, never by changing its own environment.
  std::vector<std::string> env;
  pid_t pid = -1;
  bool running = false;
  int status = 0;                 ///< raw wait status once it ended
  /// Not empty: it ended but its status is unknown (wait4 failed: ECHILD, reaped elsewhere), and
  /// status is kStatusUnknown; why.
  std::string wait_error = {};
  // Over every incarnation of this name (a crashed and restarted process), once it ended.
  long peak_rss_kb = 0;           ///< the largest ru_maxrss
  double cpu_s = 0.0;             ///< user + system CPU time, summed
  long context_switches = 0;      ///< voluntary + involuntary, summed
  int starts = 0;                 ///< how many times it was started
};

/// The status a process reports for a wait status: its exit status, else 128 + the signal.
int exit_code_of(int wait_status);

/// Whether a wait status is exit status 0.
bool exited_cleanly(int wait_status);

/// "exit status 3", "killed by signal 9 (Killed)".
std::string describe_status(int wait_status);
/// describe_status of its status, or its wait_error when its status is unknown.
std::string describe_status(const Child& child);

/// User + system CPU time of a getrusage / wait4 record, in seconds.
double cpu_seconds(const struct rusage& usage);

class Supervisor {
 public:
  /// Starts a child; it dies with this process (PR_SET_PDEATHSIG). A name that ran before keeps
  /// the usage of its earlier incarnations. Throws std::runtime_error (also while a child of that
  /// name still runs).
  void start(Child child);

  /// Reaps ended children without blocking; returns every child that ended since the last call,
  /// also those that wait_ended or wait_all reaped, each once.
  std::vector<Child> reap();

  /// SIGTERM to every running child, then SIGKILL to those still running after `grace_ms`.
  void stop_all(int grace_ms);

  /// Waits up to `timeout_ms` for every child to end on its own; false if some still run.
  bool wait_all(int timeout_ms);

  bool any_running() const;
  /// Waits up to timeout_ms for the named child to end; true when it has.
  bool wait_ended(const std::string& name, int timeout_ms);
  const std::map<std::string, Child>& children() const { return children_; }

  /// CPU time and context switches so far, of every running child and of this process together
  /// (from /proc), to tell the ticking part of a run from its startup.
  struct Usage {
    double cpu_s = 0.0;
    long context_switches = 0;
  };
  Usage usage_now() const;

 private:
  void collect();  // reaps without blocking into unreported_
  std::map<std::string, Child> children_;
  std::vector<Child> unreported_;  // ended, not yet returned by reap()
};

}  // namespace herd::cli
