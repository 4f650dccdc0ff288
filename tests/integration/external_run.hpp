// Runs with an agent of another program: `herd run --external NAME`, the agent started on the
// command line herd run prints for NAME, and the all-herd run to compare it with.
#pragma once

#include "harness.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace herd::test {

struct ExternalRun {
  Result herd;              // herd run's exit status and output
  std::string command;      // the command line herd run printed for the external agent
  int agent_exit = -1;      // the external agent's exit status (-1: killed or timed out)
  std::string agent_log;    // its output
  std::string dir;          // the run directory
};

/// `herd run SCENARIO --external NAME` on `domain` into `dir`; the shell line it prints for NAME
/// is run with `agent` (an argv prefix, e.g. {python3, sheep.py}) in place of herd's binary, so
/// that the agent gets the printed environment and flags. `env` (NAME=VALUE) is added to it;
/// `herd_args` go to herd run (`--discovery star` ...).
ExternalRun run_external(const std::string& scenario, const std::string& name, int domain,
                         const std::vector<std::string>& agent, const std::string& dir,
                         const std::vector<std::string>& env = {}, double timeout_s = 240.0,
                         const std::vector<std::string>& herd_args = {});

/// The same scenario with every agent herd's own (lockstep, UDP as an external run takes it).
Result run_all_herd(const std::string& scenario, int domain, const std::string& dir);

/// Rows of DIR/latency.csv for `agent` whose status is ok and whose round trip is positive.
int answered_ticks(const std::string& dir, const std::string& agent);


}  // namespace herd::test
