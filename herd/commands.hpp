// The subcommands of `herd`: run, plan, check.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace herd::cli {

struct RunOptions {
  std::string scenario;
  std::string out_dir;            ///< empty: runs/<scenario>-<timestamp>/
  std::string mode;               ///< empty: the scenario's
  std::optional<int> domain;
  std::string log_level = "info";        ///< the world's
  std::string agent_log_level = "info";  ///< the agents' (their logs go to DIR/logs/)
  double startup_timeout_s = 30.0;
  bool plot = true;
  std::string faults;             ///< fault plan file; wins over the scenario's `faults:` section
  std::string qos;                ///< QoS set of the per-tick topics (empty: $HERD_QOS, else reliable)
  std::string miss_policy;        ///< lockstep: hold or zero (empty: the scenario's)
  std::string transport;          ///< auto, udp or shm (empty: $HERD_TRANSPORT, else auto; a fault plan forces udp)
  std::string discovery = "auto"; ///< auto, simple (multicast) or server (one inside herd run)
  bool statistics = false;        ///< Fast DDS statistics DataWriters in every process
  bool in_process = false;        ///< the whole method in herd itself (run_local): no DDS, no processes
  bool secure = false;            ///< DDS Security: every process with its own identity (keys.hpp)
  std::string keys;               ///< keystore of `herd keys` (empty with secure: made in DIR/keys)
  bool view = false;              ///< serve the live view beside the run (herd view)
  int view_port = 8765;           ///< its port on 127.0.0.1 (0: any free port)
  std::string resume;             ///< a run directory to go on with from its last checkpoint
  std::string strategy;           ///< sheepdog strategy (empty: the scenario's sheepdog.strategy)
  std::vector<std::string> external;  ///< agents herd run leaves to the user ("sheep-4", "sheepdog")
};

/// From this many sheep on, herd run starts a discovery server (`--discovery auto`) and uses the
/// QoS set reliable_large (no --qos, no $HERD_QOS).
constexpr int kLargeFormationSheep = 16;

int run(const RunOptions& options);
int plan(const std::string& scenario);
int check(const std::string& scenario);

}  // namespace herd::cli
