// herd-static-endpoints: writes the static endpoint file of a run (static_endpoints.hpp) for the
// processes started with --discovery static: herd run, an image, a ConfigMap.
#include "herd/dds/node.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/static_endpoints.hpp"
#include "herd/file_io.hpp"
#include "herd/scenario.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>

int main(int argc, char** argv) {
  using namespace herd;
  CLI::App app{"herd-static-endpoints: the static endpoint file of a run, for --discovery static"};
  std::string scenario_file, qos = herd::dds::kDefaultQos, out;
  int sheep = -1;
  app.add_option("--scenario", scenario_file, "scenario file: the run's sheep come from it");
  app.add_option("--sheep", sheep, "sheep ids 1..N instead of a scenario")->check(CLI::Range(0, 8000));
  app.add_option("--qos", qos, "the run's QoS set (the --qos its processes get)")->capture_default_str();
  app.add_option("--out", out, "the file to write")->required();
  if (auto code = herd::parse_command_line(app, argc, argv)) return *code;
  if (scenario_file.empty() == (sheep < 0)) {
    std::fprintf(stderr, "error: give exactly one of --scenario and --sheep\n");
    return kExitBadInput;
  }
  try {
    if (!scenario_file.empty()) {
      const Scenario s = load_scenario(scenario_file);
      sheep = s.formation.ids.empty() ? 0 : *std::max_element(s.formation.ids.begin(), s.formation.ids.end());
    }
    herd::dds::write_static_endpoints(out, sheep, qos);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const herd::dds::DdsError& e) {  // a QoS set the profiles file lacks
    std::fprintf(stderr, "error: --qos %s: %s\n", qos.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntime;
  }
  std::printf("static endpoints of %d sheep (QoS set %s) in %s\n", sheep, qos.c_str(), out.c_str());
  return kExitGoalReached;
}
