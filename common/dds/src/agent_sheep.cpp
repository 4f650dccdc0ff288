// The SDK's sheep process: herd-sheep's flags, the session, and one law answering each tick.
#include "herd/agent.hpp"

#include "agent_cli.hpp"
#include "herd/dds/agent_session.hpp"
#include "herd/dds/convert.hpp"
#include "herd/dds/end_process.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <memory>

namespace herd {

SheepContext sheep_context(const Scenario& scenario, int id) {
  const Formation& f = scenario.formation;
  if (f.index_of(id) < 0)
    throw ScenarioError(scenario.def.source, "formation.sheep",
                        "scenario '" + scenario.def.name + "' has no sheep " + std::to_string(id));
  SheepContext c;
  c.id = id;
  c.role = f.role_of(id);
  for (const Edge& e : f.out_edges(id)) c.targets.push_back({e.to, e.d});
  if (c.targets.size() == 2) {
    const Vec2& p_i = f.shape[f.index_of(id)];
    const Vec2& p_j = f.shape[f.index_of(c.targets[0].to)];
    const Vec2& p_l = f.shape[f.index_of(c.targets[1].to)];
    c.side = cross(p_l - p_j, p_i - p_j) >= 0.0 ? 1 : -1;
  }
  c.params = scenario.def.control;
  c.v_max = scenario.def.max_speed_of(id);
  c.scenario = &scenario;
  return c;
}

namespace {

/// The scenario's own law from the registry, as a SheepFn.
SheepFn registry_law(const Scenario& scenario, int id) {
  std::shared_ptr<const SheepLaw> law = make_sheep_law(scenario.def.sheep_law, scenario.formation, id,
                                                       scenario.def.control, scenario.def.max_speed_of(id));
  spdlog::info("sheep {} is a {} (law {})", id, to_string(law->role()), scenario.def.sheep_law);
  return [law](const SheepObservation& obs, const SheepContext&) { return law->command(obs); };
}

int serve_sheep(const CommonOptions& common, int id, double wait_s, SheepFn law) {
  setup_logging(dds::agent_name(id), common.log_level);
  install_stop_signals();
  dds::install_partition_signals();
  const auto joined = dds::AgentSession::join(resolve_domain(common), id, resolve_node_options(common, dds::agent_name(id)),
                                              common.run_id, std::chrono::milliseconds(long(wait_s * 1000)));
  dds::AgentSession& session = *joined;
  // Owned by the answer: DDS threads may still call it while the session closes.
  const auto context = std::make_shared<const SheepContext>(sheep_context(session.scenario(), id));
  if (!law)
    law = registry_law(session.scenario(), id);
  else
    spdlog::info("sheep {} is a {} (its own law)", id, to_string(context->role));
  session.start([law, context](const msg::Observation& obs, msg::Command& cmd) {
    cmd.velocity(dds::to_msg(law(dds::sheep_observation(obs), *context)));
  });
  end_process(session.serve());  // the participant is not deleted (end_process.hpp)
}

}  // namespace

int run_sheep(int argc, char** argv, SheepFn law, const std::string& program) {
  AgentArgs args;
  if (auto code = parse_agent_args(argc, argv, program + ": one sheep of the formation, over DDS", true, args))
    return *code;
  return exit_status_of([&] { return serve_sheep(args.common, args.id, args.wait_s, std::move(law)); });
}

}  // namespace herd
