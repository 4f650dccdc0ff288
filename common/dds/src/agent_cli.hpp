// The command line of an agent process (herd-sheep, herd-sheepdog, a user's own agent).
#pragma once

#include "herd/dds/process.hpp"

#include <optional>
#include <string>

namespace herd {

struct AgentArgs {
  CommonOptions common;
  int id = 0;           ///< the sheep's id (sheep only)
  double wait_s = 60.0; ///< seconds to wait for the scenario announcement
};

/// Parses an agent's flags (--id too when `with_id`) into `args`. Returns the exit status when
/// the process ends here (--help: 0; a bad or missing flag: 2), else nothing. One file parses
/// every agent's flags: CLI11 compiles into each file that uses it, seconds each.
std::optional<int> parse_agent_args(int argc, char** argv, const std::string& description, bool with_id,
                                    AgentArgs& args);

}  // namespace herd
