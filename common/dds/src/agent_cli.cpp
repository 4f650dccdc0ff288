// The command line of an agent process: herd's common flags, --wait, and a sheep's --id.
#include "agent_cli.hpp"

#include <CLI/CLI.hpp>

namespace herd {

std::optional<int> parse_agent_args(int argc, char** argv, const std::string& description, bool with_id,
                                    AgentArgs& args) {
  CLI::App app{description};
  if (with_id)
    app.add_option("--id", args.id, "this sheep's id in the scenario")->required()->check(CLI::PositiveNumber);
  app.add_option("--wait", args.wait_s, "seconds to wait for the scenario announcement")->capture_default_str();
  add_common_options(app, args.common);
  return parse_command_line(app, argc, argv);
}

}  // namespace herd
