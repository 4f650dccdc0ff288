// herd-sheepdog: map, A*, waypoints and the positioning/pushing laws. It observes everything,
// writes its velocity command and publishes its status (phase, waypoint, plan).
#include "herd/dds/agent_session.hpp"
#include "herd/dds/convert.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/node.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/local_run.hpp"
#include "herd/strategy_registry.hpp"

#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
  using namespace herd;
  CLI::App app{"herd-sheepdog: the sheepdog, over DDS"};
  CommonOptions common;
  double wait_s = 60.0;
  app.add_option("--wait", wait_s, "seconds to wait for the scenario announcement")->capture_default_str();
  add_common_options(app, common);
  CLI11_PARSE(app, argc, argv);

  try {
    setup_logging("sheepdog", common.log_level);
    install_stop_signals();
    herd::dds::install_partition_signals();
    const auto joined =
        herd::dds::AgentSession::join(resolve_domain(common), kSheepdogId, resolve_node_options(common, herd::dds::agent_name(kSheepdogId)),
                                      common.run_id, std::chrono::milliseconds(long(wait_s * 1000)));
    herd::dds::AgentSession& session = *joined;
    const Scenario& scenario = session.scenario();
    const auto strategy = make_sheepdog_strategy(scenario.def.dog_strategy, sheepdog_config(scenario), scenario.map);
    SheepdogStrategy& dog = *strategy;
    spdlog::info("strategy {}, plan: {} waypoints, path {:.2f} m, R_F {:.3f} m, eps {:.2f} m",
                 scenario.def.dog_strategy, scenario.plan.waypoints.size(), scenario.plan.path_length_m, scenario.formation.R_F,
                 scenario.eps);

    auto& status_writer =
        session.node().writer<msg::SheepdogStatusPubSubType>(herd::dds::kSheepdogStatusTopic, herd::dds::kDurableWriter);
    msg::SheepdogStatus status;
    status.run_id(session.run_id());
    for (const Vec2& w : dog.config().waypoints) status.waypoints().push_back(herd::dds::to_msg(w));
    auto publish_status = [&](std::uint64_t tick, const std::string& event) {
      status.tick(tick);
      status.phase(herd::dds::to_msg(dog.phase()));
      status.waypoint(static_cast<std::uint32_t>(dog.waypoint()));
      status.event(event);
      if (!status_writer.write(status))
        spdlog::warn("DDS refused the sheepdog status '{}' ({}): not sent", event, status_writer.last_failure());
    };
    publish_status(0, "started");

    bool resumed = false;
    std::uint64_t last_tick = 0;
    session.start([&](const msg::Observation& obs, msg::Command& cmd) {
      // A restarted sheepdog carries on from the phase and waypoint the world last heard; so does
      // one whose world restarted from a checkpoint (the tick goes back, or repeats): its own
      // phase and waypoint are those of a later tick.
      if (!resumed || obs.tick() <= last_tick) {
        resumed = true;
        dog.restore(herd::dds::from_msg(obs.resume_phase()), obs.resume_waypoint());
        if (obs.tick() > 0)
          spdlog::info("resumed at t={:.2f}: {} towards waypoint {}", obs.t(), to_string(dog.phase()), dog.waypoint());
        publish_status(obs.tick(), "resumed");
      }
      last_tick = obs.tick();
      std::vector<Vec2> sheep(scenario.formation.ids.size(), Vec2::Zero());
      for (const auto& n : obs.neighbours()) {
        const int k = scenario.formation.index_of(n.id());
        if (k >= 0) sheep[static_cast<std::size_t>(k)] = herd::dds::from_msg(n.position());
      }
      dog.observe_sheep(sheep);
      const SheepdogStep step = dog.step(herd::dds::from_msg(obs.self()), herd::dds::from_msg(obs.c_F()), obs.t());
      cmd.velocity(herd::dds::to_msg(step.v));
      cmd.phase(herd::dds::to_msg(step.phase));
      cmd.waypoint(static_cast<std::uint32_t>(step.waypoint));
      for (const std::string& e : step.events) {
        spdlog::info("t={:.2f} {}", obs.t(), e);
        publish_status(obs.tick(), e);
      }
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
