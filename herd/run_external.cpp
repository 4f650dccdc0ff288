// herd run --external: the command and environment that start each agent herd run leaves out.
#include "run_steps.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/node.hpp"

#include <cstdio>
#include <cstdlib>

namespace herd::cli {

namespace {

// The variables of a child's environment that herd's binaries (and Fast DDS in them) read.
const std::vector<std::string> kShownVariables{"HERD_PROFILES", "ROS_DISCOVERY_SERVER", "FASTDDS_STATISTICS"};

std::string quoted(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                             "0123456789_./:=,@%+-") == std::string::npos;
  if (plain) return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// NAME's value in a "NAME=VALUE" list; nullopt when absent.
std::optional<std::string> value_in(const std::vector<std::string>& env, const std::string& name) {
  for (const std::string& v : env)
    if (v.compare(0, name.size() + 1, name + "=") == 0) return v.substr(name.size() + 1);
  return std::nullopt;
}

}  // namespace

std::string shell_command(const Child& agent, const std::vector<std::string>& shown) {
  std::string unset, assignments;
  for (const std::string& name : shown) {
    if (const auto value = value_in(agent.env, name))
      assignments += name + "=" + quoted(*value) + " ";
    else if (std::getenv(name.c_str()))  // the user's shell would hand herd's own value on
      unset += "-u " + name + " ";
  }
  std::string line = unset.empty() ? assignments : "env " + unset + assignments;
  for (std::size_t k = 0; k < agent.argv.size(); ++k) line += (k ? " " : "") + quoted(agent.argv[k]);
  return line;
}

void print_external(const std::vector<Child>& agents, const std::string& run_id) {
  for (Child agent : agents) {
    // Where herd's own binaries find the profiles: said outright, for a shell elsewhere.
    if (!value_in(agent.env, "HERD_PROFILES")) agent.env.push_back("HERD_PROFILES=" + dds::profiles_file());
    const std::string line = shell_command(agent, kShownVariables);
    spdlog::info("external {}: waiting for it (run {}); start it with: {}", agent.name, run_id, line);
    std::printf("external %s: %s\n", agent.name.c_str(), line.c_str());
  }
  std::fflush(stdout);
}

}  // namespace herd::cli
