// herd-sheep: one sheep. It knows only its id; role, targets, distances and gains come from the
// scenario topic. It reads its own observation and writes its own velocity command.
#include "herd/dds/agent_session.hpp"
#include "herd/dds/convert.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/node.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/strategy_registry.hpp"

#include <spdlog/spdlog.h>

#include <memory>

int main(int argc, char** argv) {
  using namespace herd;
  CLI::App app{"herd-sheep: one sheep of the formation, over DDS"};
  CommonOptions common;
  int id = 0;
  double wait_s = 60.0;
  app.add_option("--id", id, "this sheep's id in the scenario")->required()->check(CLI::PositiveNumber);
  app.add_option("--wait", wait_s, "seconds to wait for the scenario announcement")->capture_default_str();
  add_common_options(app, common);
  CLI11_PARSE(app, argc, argv);

  try {
    setup_logging(herd::dds::agent_name(id), common.log_level);
    install_stop_signals();
    herd::dds::install_partition_signals();
    const auto joined =
        herd::dds::AgentSession::join(resolve_domain(common), id, resolve_node_options(common, herd::dds::agent_name(id)),
                                      common.run_id, std::chrono::milliseconds(long(wait_s * 1000)));
    herd::dds::AgentSession& session = *joined;
    const Scenario& scenario = session.scenario();
    const auto owned = make_sheep_law(scenario.def.sheep_law, scenario.formation, id, scenario.def.control,
                                      scenario.def.max_speed_of(id));
    const SheepLaw& law = *owned;
    spdlog::info("sheep {} is a {} (law {})", id, to_string(law.role()), scenario.def.sheep_law);
    session.start([&law](const msg::Observation& obs, msg::Command& cmd) {
      cmd.velocity(herd::dds::to_msg(law.command(herd::dds::sheep_observation(obs))));
    });
    return session.serve();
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
