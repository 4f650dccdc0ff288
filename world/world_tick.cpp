// One tick of the world over DDS: observations out, commands in (lockstep or realtime), the
// commands handed to the tick engine, and what arrived late or never.
#include "world_app.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/process.hpp"

#include <chrono>

namespace herd::world {

using Clock = std::chrono::steady_clock;

void WorldApp::fill_observation(int id) {
  observation_.tick(tick());
  observation_.t(t());
  if (id == kSheepdogId) {
    dds::fill_sheepdog_observation(world(), observation_);
    observation_.resume_phase(dds::to_msg(engine_.phase()));
    observation_.resume_waypoint(static_cast<std::uint32_t>(engine_.waypoint()));
  } else {
    dds::fill_sheep_observation(world().observe_sheep(id), observation_);
  }
}

void WorldApp::publish_observations() {
  wall_.tick_sent_ns = now_ns();
  inbox_.published(tick());
  for (int id = 0; id < agents_; ++id) {
    if (planned_down(id)) continue;  // crashed or cut off as planned: nothing for it to repair later
    fill_observation(id);
    observation_.seq(ledger_.next_observation(id));
    observation_.world_sent_ns(now_ns());
    if (sent(writers_.observation[id]->write(observation_), *writers_.observation[id], "observation"))
      ledger_.observation_sent(id);
  }
}

void WorldApp::publish_clock() {
  msg::Clock c;
  c.run_id(run_id_);
  c.tick(tick());
  c.t(t());
  sent(writers_.clock->write(c), *writers_.clock, "clock");
}

// A command in: its round trip into the books and latency.csv; if it is in time ("ok"), the
// tick engine moves the agent with it.
void WorldApp::take(int id, const Inbox::Arrival& arrival, const char* status) {
  const msg::Command& c = arrival.command;
  const double rtt = (arrival.arrived_ns - c.world_sent_ns()) / 1e3;
  const double agent = (c.agent_sent_ns() - c.agent_recv_ns()) / 1e3;
  deadline_.add_rtt_us(rtt);
  latency_.answered(c.tick(), rtt, agent);
  recorder_.latency(c.tick(), agent_name(id), rtt, agent, status);
  if (std::string(status) != "ok") return;
  ledger_.answered(id);
  if (!ledger_.agent(id).up) mark_up(id, "its commands arrive again");
  // A sheep's phase and waypoint mean nothing; the sheepdog's must be ones the world knows.
  const std::optional<Phase> phase = dds::phase_from_msg(c.phase());
  if (id == kSheepdogId && (!phase || !engine_.valid_waypoint(c.waypoint())))
    return reject(id, phase ? "with a waypoint the scenario does not have (" + std::to_string(c.waypoint()) +
                                  "; it has 0.." + std::to_string(engine_.waypoint_count() - 1) + ")"
                            : "with a phase the world does not know (" + std::to_string(int(c.phase())) + ")");
  const Phase guidance = phase.value_or(Phase::Positioning);
  if (engine_.simulated()) {
    // It sets off back to the world in simulated time; it moves the agent when it arrives.
    engine_.answer(id, {dds::from_msg(c.velocity()), guidance, c.waypoint(), shown_state_tick_[id]});
    return;
  }
  if (!engine_.command(id, dds::from_msg(c.velocity()))) reject(id, "that is not finite");
  if (id == kSheepdogId) engine_.guidance(guidance, c.waypoint());
}

// The agent's previous velocity (and the sheepdog's previous guidance) stays; the run goes on.
void WorldApp::reject(int id, const std::string& what) {
  ledger_.rejected(id);
  const std::uint64_t n = ledger_.agent(id).rejected;
  if (n <= 20 || n % 100 == 0) recorder_.event(t(), "rejected a command " + what + " from " + agent_name(id));
}

void WorldApp::collect_lockstep() {
  const std::vector<bool> waiting = ledger_.up();
  inbox_.expect(tick(), waiting);
  publish_observations();
  settle_arrivals(waiting);
}

void WorldApp::settle_arrivals(const std::vector<bool>& waiting) {
  inbox_.wait_all(Clock::now() + std::chrono::microseconds(long(deadline_.deadline_ms() * 1000)));
  const auto arrivals = inbox_.take_expected();
  std::int64_t last = 0;
  bool all = true;
  for (int id = 0; id < agents_; ++id) {
    if (arrivals[id]) {
      take(id, *arrivals[id], "ok");
      last = std::max(last, arrivals[id]->arrived_ns);
    } else if (waiting[id] && ledger_.agent(id).up) {
      all = false;
      record_miss(id);
    }
  }
  if (all && last > 0) latency_.tick_answered(tick(), (last - wall_.tick_sent_ns) / 1e3);
  take_late();
  settle_pending(false);
}

void WorldApp::record_miss(int id) {
  const bool lost = ledger_.missed(tick(), id);
  // In simulated time the policy acts when no command arrives by the model (apply_arrived).
  if (scenario_.def.simulation.miss_policy == MissPolicy::Zero && !engine_.simulated())
    engine_.command(id, Vec2::Zero());
  // else: the previous command is held; WorldModel keeps the last velocity it accepted.
  const std::uint64_t missed = ledger_.agent(id).missed;
  if (missed <= 20 || missed % 100 == 0)
    recorder_.event(t(), "missed: no command from " + agent_name(id) + " for tick " + std::to_string(tick()) +
                             " within " + std::to_string(deadline_.deadline_ms()) + " ms (" +
                             std::to_string(missed) + " so far)");
  if (lost)
    mark_down(id, std::to_string(CommandLedger::kLostAfterMisses) + " ticks in a row without a command");
}

void WorldApp::take_late() {
  for (const Inbox::Arrival& late : inbox_.take_late()) {
    const int id = late.command.agent();
    take(id, late, "late");
    ledger_.late(late.command.tick(), id);
  }
}

void WorldApp::settle_pending(bool all) {
  for (const auto& [lost_tick, id] : ledger_.settle(tick(), all))
    recorder_.latency(lost_tick, agent_name(id), -1, -1, "lost");
}

void WorldApp::collect_realtime() {
  const auto arrivals = inbox_.take_newest();
  for (int id = 0; id < agents_; ++id)
    if (arrivals[id]) {
      take(id, *arrivals[id], "ok");
      latency_.applied(id, arrivals[id]->command.tick(), arrivals[id]->command.world_sent_ns());
    }
  // How old each command in force is: the observation it answers was sent that long ago.
  latency_.sample_ages(tick(), now_ns(), ledger_.up());
  inbox_.take_late();  // in realtime every newest command counts; nothing is late
  publish_observations();
}

}  // namespace herd::world
