// The SDK's sheepdog process: herd-sheepdog's flags, the session, its status topic, and one
// strategy answering each tick.
#include "herd/agent.hpp"

#include "agent_cli.hpp"
#include "herd/dds/agent_session.hpp"
#include "herd/dds/end_process.hpp"
#include "herd/dds/convert.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/local_run.hpp"

namespace herd {

namespace {

/// The sheepdog's status topic: phase, waypoint and the event that changed them.
class StatusPublisher {
 public:
  StatusPublisher(dds::AgentSession& session, const SheepdogStrategy& dog)
      : dog_(dog),
        writer_(session.node().writer<msg::SheepdogStatusPubSubType>(dds::kSheepdogStatusTopic, dds::kDurableWriter)) {
    status_.run_id(session.run_id());
    for (const Vec2& w : dog.config().waypoints) status_.waypoints().push_back(dds::to_msg(w));
  }
  void publish(std::uint64_t tick, const std::string& event) {
    status_.tick(tick);
    status_.phase(dds::to_msg(dog_.phase()));
    status_.waypoint(static_cast<std::uint32_t>(dog_.waypoint()));
    status_.event(event);
    if (!writer_.write(status_))
      spdlog::warn("DDS refused the sheepdog status '{}' ({}): not sent", event, writer_.last_failure());
  }

 private:
  const SheepdogStrategy& dog_;
  dds::Writer<msg::SheepdogStatus>& writer_;
  msg::SheepdogStatus status_;
};

/// One tick: the observation handed to the strategy, its step written into the command.
struct DogAnswer {
  const Scenario& scenario;
  SheepdogStrategy& dog;
  StatusPublisher& status;
  bool resumed = false;
  std::uint64_t last_tick = 0;

  void operator()(const msg::Observation& obs, msg::Command& cmd) {
    // A restarted sheepdog carries on from the phase and waypoint the world last heard; so does
    // one whose world restarted from a checkpoint (the tick goes back, or repeats): its own
    // phase and waypoint are those of a later tick.
    if (!resumed || obs.tick() <= last_tick) {
      resumed = true;
      dog.restore(dds::from_msg(obs.resume_phase()), obs.resume_waypoint());
      if (obs.tick() > 0)
        spdlog::info("resumed at t={:.2f}: {} towards waypoint {}", obs.t(), to_string(dog.phase()), dog.waypoint());
      status.publish(obs.tick(), "resumed");
    }
    last_tick = obs.tick();
    std::vector<Vec2> sheep(scenario.formation.ids.size(), Vec2::Zero());
    for (const auto& n : obs.neighbours()) {
      const int k = scenario.formation.index_of(n.id());
      if (k >= 0) sheep[static_cast<std::size_t>(k)] = dds::from_msg(n.position());
    }
    dog.observe_sheep(sheep);
    const SheepdogStep step = dog.step(dds::from_msg(obs.self()), dds::from_msg(obs.c_F()), obs.t());
    cmd.velocity(dds::to_msg(step.v));
    cmd.phase(dds::to_msg(step.phase));
    cmd.waypoint(static_cast<std::uint32_t>(step.waypoint));
    for (const std::string& e : step.events) {
      spdlog::info("t={:.2f} {}", obs.t(), e);
      status.publish(obs.tick(), e);
    }
  }
};

int serve_sheepdog(const CommonOptions& common, double wait_s, const SheepdogStrategyFactory& factory) {
  setup_logging("sheepdog", common.log_level);
  install_stop_signals();
  dds::install_partition_signals();
  const auto joined =
      dds::AgentSession::join(resolve_domain(common), kSheepdogId, resolve_node_options(common, dds::agent_name(kSheepdogId)),
                              common.run_id, std::chrono::milliseconds(long(wait_s * 1000)));
  dds::AgentSession& session = *joined;
  const Scenario& scenario = session.scenario();
  const std::string name = factory ? "its own" : scenario.def.dog_strategy;
  const auto strategy = factory ? factory(sheepdog_config(scenario), scenario.map)
                                : make_sheepdog_strategy(scenario.def.dog_strategy, sheepdog_config(scenario), scenario.map);
  if (!strategy) throw std::invalid_argument("the sheepdog strategy factory made no strategy");
  spdlog::info("strategy {}, plan: {} waypoints, path {:.2f} m, R_F {:.3f} m, eps {:.2f} m", name,
               scenario.plan.waypoints.size(), scenario.plan.path_length_m, scenario.formation.R_F, scenario.eps);
  StatusPublisher status(session, *strategy);
  status.publish(0, "started");
  // The session (declared first) closes before the strategy and the status go: no DDS thread
  // answers with them after.
  auto answer = std::make_shared<DogAnswer>(DogAnswer{scenario, *strategy, status});
  session.start([answer](const msg::Observation& obs, msg::Command& cmd) { (*answer)(obs, cmd); });
  // The participant is not deleted (end_process): no DDS thread calls the strategy after this.
  end_process(session.serve());
}

}  // namespace

int run_sheepdog(int argc, char** argv, SheepdogStrategyFactory factory, const std::string& program) {
  AgentArgs args;
  if (auto code = parse_agent_args(argc, argv, program + ": the sheepdog, over DDS", false, args)) return *code;
  return exit_status_of([&] { return serve_sheepdog(args.common, args.wait_s, factory); });
}

}  // namespace herd
