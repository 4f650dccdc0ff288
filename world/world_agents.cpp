// Between ticks: agents lost and back, faults the supervisor injected, foreign writers, progress.
#include "world_app.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

namespace herd::world {

void WorldApp::mark_down(int id, const std::string& why) {
  if (!ledger_.mark_down(id)) return;
  engine_.command(id, Vec2::Zero());  // a lost agent's body stays where it is
  recorder_.event(t(), "agent lost: " + agent_name(id) + " (" + why + ")");
  spdlog::warn("t={:.2f} agent lost: {} ({})", t(), agent_name(id), why);
}

void WorldApp::mark_up(int id, const std::string& why) {
  if (!ledger_.mark_up(id)) return;
  recorder_.event(t(), "agent back: " + agent_name(id) + " (" + why + ")");
  spdlog::info("t={:.2f} agent back: {} ({})", t(), agent_name(id), why);
}

void WorldApp::note_fault(const msg::FaultNotice& f) {
  const std::string kind = dds::to_string(f.kind());
  recorder_.event(t(), "fault injected at t=" + std::to_string(f.t()) + ": " + kind + " " + f.process());
  if (f.kind() == msg::FAULT_CRASH || f.kind() == msg::FAULT_PARTITION)
    windows_.push_back({kind, f.process(), f.t(), -1.0});
  const std::string closes = f.kind() == msg::FAULT_RESTART ? "crash" : (f.kind() == msg::FAULT_HEAL ? "partition" : "");
  for (FaultWindow& w : windows_)
    if (w.kind == closes && w.process == f.process() && w.to < 0) w.to = f.t();
  if (f.kind() == msg::FAULT_CRASH)
    for (int id = 0; id < agents_; ++id)
      if (agent_name(id) == f.process() && !(schedule_ && schedule_->involves(id)))
        mark_down(id, "killed by the supervisor");  // planned: it was out from its planned tick
}

void WorldApp::handle_notices() {
  notices_.take(told_);
  for (const Notices::Liveliness& n : told_.liveliness) {
    recorder_.event(t(), "liveliness: " + agent_name(n.agent) + (n.alive ? " is alive" : " lost"));
    // A planned crash is no news; a restarted agent's old participant may leave after it is back.
    if (!n.alive && !(schedule_ && schedule_->involves(n.agent))) mark_down(n.agent, "its DDS participant left");
  }
  told_.liveliness.clear();
  for (const msg::FaultNotice& f : told_.faults) note_fault(f);
  told_.faults.clear();
  report_hellos();
  report_wrong_ticks();
  // A restarted agent says hello again once it has the scenario and its endpoints.
  const std::vector<bool> hello = inbox_.take_hellos();
  for (int id = 0; id < agents_; ++id) {
    if (hello[id] && planned_down(id))
      planned_hello_[id] = true;  // back at the tick of its planned restart (world_plan.cpp)
    else if (hello[id] && !ledger_.agent(id).up)
      mark_up(id, "hello after a restart");
  }
  if (now_ns() - wall_.last_announce_ns > 1'000'000'000) announce();
  report_foreign(false);
}

void WorldApp::report_hellos() {
  notices_.take(told_);
  for (const Notices::Refused& r : told_.refused) {
    if (!refused_hellos_.insert({r.agent, r.version}).second) continue;  // an agent repeats its hello
    const std::string line = "refused a hello from " + agent_name(r.agent) + ": it speaks protocol version " +
                             std::to_string(r.version) + ", this world " + std::to_string(msg::HERD_PROTOCOL_VERSION);
    recorder_.event(t(), line);
    spdlog::error("{}", line);
  }
  told_.refused.clear();
  for (int id : told_.unknown) {
    if (!unknown_hellos_.insert(id).second) continue;
    const std::string line = "ignored a hello for " + (id >= 0 ? agent_name(id) : "agent " + std::to_string(id)) +
                             ": scenario '" + scenario_.def.name + "' has no such agent (sheepdog, sheep-1 .. sheep-" +
                             std::to_string(agents_ - 1) + ")";
    recorder_.event(t(), line);
    spdlog::warn("{}", line);
  }
  told_.unknown.clear();
}

void WorldApp::report_wrong_ticks() {
  for (const Inbox::WrongTick& w : inbox_.take_wrong_ticks()) {
    const std::string line = agent_name(w.agent) + " tagged a command with tick " + std::to_string(w.tagged) +
                             " at tick " + std::to_string(w.published) +
                             ": not applied (a command carries the tick of the observation it answers); "
                             "counted in commands_wrong_tick, reported once";
    recorder_.event(t(), line);
    spdlog::warn("{}", line);
  }
}

int WorldApp::leave_for(const std::string& rival) {
  spdlog::error("{}", rival);
  announce();  // once more, so that the other world learns of this run too, and leaves as well
  if (!guard_.tell_rival(*writers_.scenario, std::chrono::seconds(5)))
    spdlog::warn("the other run's world did not acknowledge this run's announcement within 5 s");
  return finish_failed(rival);
}

void WorldApp::note_refused(const std::string& what, const std::string& why) {
  const std::string line = "DDS refused to send a " + what + " (" + why + "); counted in summary.json's writes_refused";
  recorder_.event(t(), line);
  spdlog::warn("t={:.2f} {}", t(), line);
}

void WorldApp::report_foreign(bool all) {
  for (const std::string& line : gate_.take_reports(all)) {
    recorder_.event(t(), line);
    spdlog::warn("t={:.2f} {}", t(), line);
  }
}

void WorldApp::report_progress(bool force) {
  const std::int64_t now = now_ns();
  if (!force && now - wall_.last_progress_ns < 1'000'000'000) return;
  const double tps = (tick() - wall_.last_progress_tick) / ((now - wall_.last_progress_ns) / 1e9);
  spdlog::info("t={:7.2f} s | c_F to goal {:6.2f} m | {:<11} waypoint {}/{} | {:6.0f} ticks/s | distortion {:.4f}",
               t(), (world().c_F() - scenario_.def.goal).norm(), to_string(engine_.phase()), engine_.waypoint(),
               scenario_.plan.waypoints.size() - 1, tps, engine_.metrics().distortion_now());
  wall_.last_progress_ns = now;
  wall_.last_progress_tick = tick();
}

}  // namespace herd::world
