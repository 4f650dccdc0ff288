// The end of a world: the last events, the end announcement, and summary.json.
#include "world_app.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <cstdlib>
#include <numeric>

namespace herd::world {

namespace {
// Fast DDS turns every participant into a client of the servers ROS_DISCOVERY_SERVER names.
std::string discovery_mode(const dds::NodeOptions& node) {
  const std::string endpoints = node.discovery == dds::kDiscoveryStatic ? ", static endpoints" : "";
  if (!node.hub.empty()) return "star (hub " + node.hub + ", unicast" + endpoints + ")";
  const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
  return servers && *servers ? std::string("server ") + servers + " (ROS_DISCOVERY_SERVER)"
                             : std::string("simple (multicast)");
}
}  // namespace

RunTimes WorldApp::times() const {
  const std::int64_t now = now_ns();
  RunTimes r;
  r.wall_s = resumed_.wall_before_s + (now - wall_.started_ns) / 1e9;
  r.ticking_s = resumed_.ticking_before_s + (wall_.ticking_ns ? (now - wall_.ticking_ns) / 1e9 : 0.0);
  r.startup_s = resumed_.startup_first_s ? *resumed_.startup_first_s
                                         : ((wall_.ticking_ns ? wall_.ticking_ns : now) - wall_.started_ns) / 1e9;
  return r;
}

int WorldApp::finish_failed(const std::string& reason) { return finish({reason, kExitRuntime, false}); }

int WorldApp::finish(const RunEnding& ending) {
  RunEnding end = ending;
  try {
    if (tick() > 0) report_progress(true);
    handle_notices();
    settle_pending(true);
    report_foreign(true);
    recorder_.event(t(), "end: " + end.reason);
    recorder_.close();
  } catch (const WriteError& e) {
    spdlog::error("{}", e.what());
    end = {"an output could not be written: " + std::string(e.what()), kExitRuntime, false};
  }
  // summary.json before the announcement: the end announced is the one this process exits with,
  // also when that last write fails.
  try {
    recorder_.summary(summary(end));
  } catch (const WriteError& e) {
    spdlog::error("{}", e.what());
    end = {"an output could not be written: " + std::string(e.what()), kExitRuntime, false};
  }
  announce_end(end);
  spdlog::info("end: {} after {:.2f} s simulated, {:.2f} s wall; outputs in {}", end.reason, t(),
               (now_ns() - wall_.started_ns) / 1e9, recorder_.dir());
  // Give the durable end announcement a moment to reach everyone before the participant goes.
  // Under message loss the repair can take a few heartbeats.
  writers_.control->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  leave_domain();
  return end.exit_code;
}

// Agents close their participants only once the world's has gone (AgentSession::serve): the
// world then removes no agent at the end, but each agent removes the world. Dozens of agents
// removed back to back while their lease timers fire is what aborted Fast DDS 2.9.1's world
// (PDP.cpp:1140); "left before" counts the participants the world still removed.
void WorldApp::leave_domain() {
  const std::size_t before = node_.departures().count();
  const std::int64_t started = now_ns();
  node_.close();
  spdlog::info("left the domain in {:.2f} s, before the agents; participants that left before: {} during the run, "
               "{} while the world closed",
               (now_ns() - started) / 1e9, before, node_.departures().count() - before);
}

void WorldApp::announce_end(const RunEnding& ending) {
  state_.publish(world(), engine_.phase(), engine_.waypoint(), engine_.metrics().distortion_now(),
                 ledger_.state().agents, windows_);  // the last state
  announce_state(msg::RUN_ENDED, ending);
  publish_clock();
}

nlohmann::json WorldApp::summary(const RunEnding& ending) const {
  nlohmann::json s = run_summary(scenario_, engine_, ending, to_string(options_.mode), times());
  s.update(transport_summary());
  s.update(commands_summary());
  s.update(latency_.summary());
  s["resumes"] = resumed_.resumes;
  s["checkpoint"] = checkpoint_summary();
  s["links"] = link_summary();
  if (options_.mode == TimeMode::Realtime) s["realtime"] = latency_.realtime_summary(scenario_.def.simulation.dt);
  nlohmann::json windows = nlohmann::json::array();
  for (const FaultWindow& w : windows_)
    windows.push_back({{"kind", w.kind}, {"process", w.process}, {"from", w.from}, {"to", w.to < 0 ? t() : w.to}});
  s["fault_windows"] = windows;
  s["agents"] = agents_summary();
  s["writes_refused"] = refused_writes_;
  s["deterministic"] = determinism();
  return s;
}

nlohmann::json WorldApp::transport_summary() const {
  const bool adaptive = deadline_.params().floor_ms < deadline_.params().ceiling_ms;
  return {{"qos", options_.node.qos},
          {"transport", wire_faults() ? "udp+faults" : options_.node.transport},
          {"discovery", discovery_mode(options_.node)},
          {"miss_policy", to_string(scenario_.def.simulation.miss_policy)},
          {"deadline_ms", deadline_.deadline_ms()},
          {"deadline", adaptive ? "adaptive" : "fixed"},
          {"secure", !options_.node.keys.empty()}};
}

std::uint64_t WorldApp::wrong_ticks() const {
  std::uint64_t n = 0;
  for (const Inbox::LinkCounts& c : inbox_.link_counts()) n += c.wrong_tick;
  return n;
}

nlohmann::json WorldApp::commands_summary() const {
  return {{"commands_missed", ledger_.total_missed()},
          {"commands_rejected", ledger_.total_rejected()},
          {"commands_late", ledger_.total_late()},
          {"commands_unanswered", ledger_.lost_commands()},
          {"foreign_commands", gate_.foreign_commands()},
          {"commands_wrong_tick", wrong_ticks()}};
}

nlohmann::json WorldApp::checkpoint_summary() const {
  const double total_us = std::accumulate(checkpoint_us_.begin(), checkpoint_us_.end(), 0.0);
  return {{"every_s", scenario_.def.simulation.checkpoint_s},
          {"every_ticks", checkpoint_every_},
          {"file", checkpoint_path(options_.out_dir)},
          {"written", checkpoint_us_.size()},
          {"write_us", percentiles(checkpoint_us_)},
          {"cost_per_tick_us", checkpoint_us_.empty() ? 0.0 : total_us / checkpoint_us_.size() / checkpoint_every_}};
}

nlohmann::json WorldApp::link_summary() const {
  std::uint64_t obs_sent = 0, obs_received = 0, obs_lost = 0, cmd_received = 0, cmd_lost = 0;
  const auto counts = inbox_.link_counts();
  for (int id = 0; id < agents_; ++id) {
    obs_sent += ledger_.agent(id).observations_sent;
    obs_received += counts[id].observations.received();
    obs_lost += counts[id].observations.lost();
    cmd_received += counts[id].commands.received();
    cmd_lost += counts[id].commands.lost();
  }
  const std::uint64_t cmd_sent = cmd_received + cmd_lost;
  auto ratio = [](std::uint64_t lost, std::uint64_t sent) { return sent ? double(lost) / sent : 0.0; };
  return {{"observation", {{"sent", obs_sent}, {"received", obs_received}, {"lost", obs_lost},
                           {"loss_ratio", ratio(obs_lost, obs_sent)}}},
          {"command", {{"sent", cmd_sent}, {"received", cmd_received}, {"lost", cmd_lost},
                       {"late", ledger_.total_late()}, {"loss_ratio", ratio(cmd_lost, cmd_sent)},
                       {"rtt_us", percentiles(latency_.rtt_us())}}}};
}

nlohmann::json WorldApp::agents_summary() const {
  nlohmann::json per_agent = nlohmann::json::object();
  const auto counts = inbox_.link_counts();
  for (int id = 0; id < agents_; ++id) {
    const AgentRecord& a = ledger_.agent(id);
    per_agent[agent_name(id)] = {{"contacts", engine_.metrics().contacts_per_agent().at(id)},
                                 {"commands_missed", a.missed},
                                 {"commands_rejected", a.rejected},
                                 {"claims_refused", engine_.claims_refused(id)},
                                 {"commands_late", a.late},
                                 {"commands_lost", counts[id].commands.lost()},
                                 {"commands_wrong_tick", counts[id].wrong_tick},
                                 {"observations_lost", counts[id].observations.lost()}};
  }
  return per_agent;
}

}  // namespace herd::world
