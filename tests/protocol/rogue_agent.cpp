// herd-rogue-agent: an agent that breaks the protocol on purpose, one way per --misbehave, for
// the protocol tests. It joins like any agent (the scenario, the run id) and then:
//   version  says hello as --id with protocol version 99, again and again
//   unknown  says hello for --id (an id the scenario lacks), then leaves
//   foreign  writes commands on sheep --id's topic without a hello, while the real one runs
//   nan      is sheep --id with herd's law, but sends a NaN velocity at ticks 50-54
//   tick     is sheep --id with herd's law, but tags its commands of ticks 50-52 with tick + 1000
//   liar     is the sheepdog, stands still and claims DONE from its first command on
//   phase    is the sheepdog with the scenario's strategy, but sends phase 7 at ticks 50-54
//   waypoint is the sheepdog with the scenario's strategy, but sends waypoint 99 at ticks 60-62
#include "herd/agent.hpp"
#include "herd/dds/agent_session.hpp"
#include "herd/dds/convert.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/local_run.hpp"
#include "herd/strategy_registry.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <limits>
#include <thread>

namespace herd {
namespace {

using namespace std::chrono_literals;

/// Hellos on herd/hello, every 100 ms for `seconds`, with the given agent id and version.
int say_hellos(dds::AgentSession& s, int agent, unsigned version, double seconds) {
  auto& hello = s.node().writer<msg::HelloPubSubType>(dds::kHelloTopic, dds::kNoticeWriter);
  hello.matched().wait_for(1, 10s);
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(long(seconds * 1000));
  while (std::chrono::steady_clock::now() < end && !stop_requested()) {
    msg::Hello h;
    h.run_id(s.run_id());
    h.agent(agent);
    h.protocol_version(version);
    h.agent_sent_ns(now_ns());
    if (!hello.write(h)) spdlog::warn("hello refused by DDS");
    std::this_thread::sleep_for(100ms);
  }
  return 0;
}

/// Commands on sheep `id`'s topic, one per observation of it, from a participant that said no
/// hello: the world must ignore and count them.
int foreign_writer(dds::AgentSession& s, int id, double seconds) {
  auto& writer = s.node().writer<msg::CommandPubSubType>(dds::command_topic(id), s.node().per_tick(dds::kCommandWriter));
  std::uint64_t seq = 0;
  s.node().reader<msg::ObservationPubSubType>(
      dds::observation_topic(id), s.node().per_tick(dds::kObservationReader),
      [&](msg::Observation& o, const dds::fdds::SampleInfo&) {
        msg::Command c;
        c.run_id(s.run_id());
        c.agent(id);
        c.tick(o.tick());
        c.seq(++seq);
        c.world_sent_ns(o.world_sent_ns());
        c.velocity(dds::to_msg(Vec2(0.5, -0.5)));
        (void)writer.write(c);
      });
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(long(seconds * 1000));
  while (std::chrono::steady_clock::now() < end && !stop_requested()) std::this_thread::sleep_for(50ms);
  s.node().close();
  spdlog::info("wrote {} commands on {}", seq, dds::command_topic(id));
  return 0;
}

/// Sheep `id` with the scenario's law, but `spoil` may change a command after the law's answer.
int spoiled_sheep(dds::AgentSession& s, int id, const std::function<void(msg::Command&)>& spoil) {
  const Scenario& sc = s.scenario();
  std::shared_ptr<const SheepLaw> law =
      make_sheep_law(sc.def.sheep_law, sc.formation, id, sc.def.control, sc.def.max_speed_of(id));
  s.start([law, spoil](const msg::Observation& obs, msg::Command& cmd) {
    cmd.velocity(dds::to_msg(law->command(dds::sheep_observation(obs))));
    spoil(cmd);
  });
  return s.serve();
}

/// The sheepdog with the scenario's strategy; `spoil` may change a command after its step.
int spoiled_sheepdog(dds::AgentSession& s, const std::function<void(msg::Command&)>& spoil) {
  const Scenario& sc = s.scenario();
  std::shared_ptr<SheepdogStrategy> dog = make_sheepdog_strategy(sc.def.dog_strategy, sheepdog_config(sc), sc.map);
  s.start([dog, spoil, &sc](const msg::Observation& obs, msg::Command& cmd) {
    std::vector<Vec2> sheep(sc.formation.ids.size(), Vec2::Zero());
    for (const auto& n : obs.neighbours()) sheep[std::size_t(sc.formation.index_of(n.id()))] = dds::from_msg(n.position());
    dog->observe_sheep(sheep);
    const SheepdogStep step = dog->step(dds::from_msg(obs.self()), dds::from_msg(obs.c_F()), obs.t());
    cmd.velocity(dds::to_msg(step.v));
    cmd.phase(dds::to_msg(step.phase));
    cmd.waypoint(static_cast<std::uint32_t>(step.waypoint));
    spoil(cmd);
  });
  return s.serve();
}

int misbehave_as_sheepdog(const std::string& how, dds::AgentSession& session) {
  if (how == "liar")
    return spoiled_sheepdog(session, [](msg::Command& c) {
      c.velocity(dds::to_msg(Vec2::Zero()));
      c.phase(msg::PHASE_DONE);
    });
  if (how == "phase")
    return spoiled_sheepdog(session, [](msg::Command& c) {
      if (c.tick() >= 50 && c.tick() < 55) c.phase(static_cast<msg::Phase>(7));
    });
  return spoiled_sheepdog(session, [](msg::Command& c) {
    if (c.tick() >= 60 && c.tick() < 63) c.waypoint(99);
  });
}

int misbehave(const std::string& how, const CommonOptions& common, int id, double seconds) {
  // The session's own id: a real one, so that the scenario check passes (id is the rogue's target).
  const bool dog = how == "liar" || how == "phase" || how == "waypoint";
  const int own = dog ? kSheepdogId : how == "unknown" ? 1 : id;
  auto session = dds::AgentSession::join(resolve_domain(common), own, resolve_node_options(common, "rogue"),
                                         common.run_id, 30s);
  if (dog) return misbehave_as_sheepdog(how, *session);
  if (how == "version") return say_hellos(*session, id, 99, seconds);
  if (how == "unknown") return say_hellos(*session, id, msg::HERD_PROTOCOL_VERSION, seconds);
  if (how == "foreign") return foreign_writer(*session, id, seconds);
  if (how == "nan")
    return spoiled_sheep(*session, id, [](msg::Command& c) {
      if (c.tick() >= 50 && c.tick() < 55) c.velocity().x(std::numeric_limits<double>::quiet_NaN());
    });
  return spoiled_sheep(*session, id, [](msg::Command& c) {
    if (c.tick() >= 50 && c.tick() < 53) c.tick(c.tick() + 1000);
  });
}

}  // namespace
}  // namespace herd

int main(int argc, char** argv) {
  using namespace herd;
  CLI::App app{"herd-rogue-agent: breaks the agent protocol on purpose (tests only)"};
  CommonOptions common;
  std::string how;
  int id = 0;
  double seconds = 5.0;
  app.add_option("--misbehave", how, "version, unknown, foreign, nan, tick, liar, phase or waypoint")
      ->required()
      ->check(CLI::IsMember({"version", "unknown", "foreign", "nan", "tick", "liar", "phase", "waypoint"}));
  app.add_option("--id", id, "the agent it acts as (or names; the sheepdog modes ignore it)");
  app.add_option("--seconds", seconds, "version, unknown, foreign: how long")->capture_default_str();
  add_common_options(app, common);
  CLI11_PARSE(app, argc, argv);
  try {
    setup_logging("rogue", common.log_level);
    install_stop_signals();
    return misbehave(how, common, id, seconds);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntime;
  }
}
