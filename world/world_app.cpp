// The world process: announces the scenario, waits for every agent, then ticks: observations
// out (with the sensing rule), commands in, Euler step, measurements, outputs.
#include "world_app.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/plan_json.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <random>
#include <sstream>
#include <thread>

namespace herd::world {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
// The first ticks include discovery and page faults; like ddsperf, leave them out of latency.
constexpr std::uint64_t kWarmupTicks = 20;

std::string make_run_id() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex << rd() << rd();
  return s.str();
}

nlohmann::json percentiles(const std::vector<double>& v) {
  return {{"p50", percentile(v, 50)}, {"p95", percentile(v, 95)}, {"p99", percentile(v, 99)},
          {"max", percentile(v, 100)}, {"samples", v.size()}};
}
}  // namespace

WorldApp::WorldApp(Scenario scenario, std::string scenario_text, WorldOptions options)
    : scenario_(std::move(scenario)),
      scenario_text_(std::move(scenario_text)),
      options_(std::move(options)),
      run_id_(make_run_id()),
      agents_(static_cast<int>(scenario_.formation.ids.size()) + 1),
      node_(options_.domain, "herd-world"),
      inbox_(agents_),
      world_(scenario_),
      metrics_(world_),
      recorder_(options_.out_dir, scenario_),
      missed_(agents_, 0),
      rejected_(agents_, 0),
      in_contact_(agents_, false) {
  scenario_writer_ = &node_.writer<msg::ScenarioAnnouncementPubSubType>(dds::kScenarioTopic, dds::kDurableWriter);
  control_writer_ = &node_.writer<msg::RunControlPubSubType>(dds::kControlTopic, dds::kDurableWriter);
  for (int id = 0; id < agents_; ++id) {
    observation_writers_.push_back(
        &node_.writer<msg::ObservationPubSubType>(dds::observation_topic(id), dds::kObservationWriter));
    node_.reader<msg::CommandPubSubType>(
        dds::command_topic(id), dds::kCommandReader,
        [this](msg::Command& c, const dds::fdds::SampleInfo&) {
          if (c.run_id() == run_id_) inbox_.deliver(c);
        });
  }
  observation_.run_id(run_id_);
}

void WorldApp::announce() {
  msg::ScenarioAnnouncement a;
  a.run_id(run_id_);
  a.source(scenario_.def.source);
  a.yaml(scenario_text_);
  a.world_sent_ns(now_ns());
  scenario_writer_->write(a);
}

bool WorldApp::wait_for_agents() {
  const auto deadline = Clock::now() + std::chrono::milliseconds(long(options_.startup_timeout_s * 1000));
  auto next_announce = Clock::now();
  while (!stop_requested()) {
    // Re-announce: a late joiner sometimes misses the transient-local sample.
    if (Clock::now() >= next_announce) {
      announce();
      next_announce = Clock::now() + 1s;
    }
    const std::vector<bool> hello = inbox_.hellos();
    std::vector<std::string> missing;
    for (int id = 0; id < agents_; ++id)
      if (!hello[id] || observation_writers_[id]->matched().current() == 0)
        missing.push_back(dds::agent_name(id));
    if (missing.empty()) return true;
    if (Clock::now() > deadline) {
      std::string names;
      for (const auto& m : missing) names += (names.empty() ? "" : ", ") + m;
      spdlog::error("startup timeout after {:.0f} s: missing {}", options_.startup_timeout_s, names);
      recorder_.event(0.0, "startup timeout: missing " + names);
      return false;
    }
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

void WorldApp::publish_observations() {
  tick_sent_ns_ = now_ns();
  observation_.tick(world_.tick());
  observation_.t(world_.t());
  for (int id = 0; id < agents_; ++id) {
    if (id == kSheepdogId)
      dds::fill_sheepdog_observation(world_, observation_);
    else
      dds::fill_sheep_observation(world_.observe_sheep(id), observation_);
    observation_.seq(++seq_);
    observation_.world_sent_ns(now_ns());
    observation_writers_[id]->write(observation_);
  }
}

void WorldApp::apply(int id, const Inbox::Arrival& arrival) {
  const msg::Command& c = arrival.command;
  if (world_.tick() >= kWarmupTicks) {
    rtt_us_.push_back((arrival.arrived_ns - c.world_sent_ns()) / 1e3);
    agent_us_.push_back((c.agent_sent_ns() - c.agent_recv_ns()) / 1e3);
  }
  if (!world_.set_command(id, dds::from_msg(c.velocity()))) {
    ++rejected_[id];
    recorder_.event(world_.t(), "rejected a command that is not finite from " + dds::agent_name(id));
  }
  if (id == kSheepdogId) note_dog(c);
}

void WorldApp::note_dog(const msg::Command& c) {
  const auto phase = static_cast<Phase>(c.phase());
  if (phase == phase_ && c.waypoint() == waypoint_) return;
  if (c.waypoint() != waypoint_)
    recorder_.event(world_.t(), "waypoint " + std::to_string(waypoint_) + " reached, now " +
                                    std::to_string(c.waypoint()));
  if (phase != phase_) recorder_.event(world_.t(), std::string("phase ") + to_string(phase));
  phase_ = phase;
  waypoint_ = c.waypoint();
}

WorldApp::TickOutcome WorldApp::collect_lockstep() {
  inbox_.expect(world_.tick());
  publish_observations();
  inbox_.wait_all(Clock::now() + std::chrono::microseconds(long(scenario_.def.simulation.deadline_ms * 1000)));
  const auto arrivals = inbox_.take_expected();
  std::int64_t last = 0;
  bool all = true;
  for (int id = 0; id < agents_; ++id) {
    if (arrivals[id]) {
      apply(id, *arrivals[id]);
      last = std::max(last, arrivals[id]->arrived_ns);
    } else {
      all = false;
      // The previous command is held: WorldModel keeps the last velocity it accepted.
      ++missed_[id];
      recorder_.event(world_.t(), "missed: no command from " + dds::agent_name(id) + " for tick " +
                                      std::to_string(world_.tick()) + " by the deadline");
    }
  }
  if (all && world_.tick() >= kWarmupTicks) tick_rtt_us_.push_back((last - tick_sent_ns_) / 1e3);
  return {phase_, waypoint_};
}

WorldApp::TickOutcome WorldApp::collect_realtime() {
  const auto arrivals = inbox_.take_newest();
  for (int id = 0; id < agents_; ++id)
    if (arrivals[id]) apply(id, *arrivals[id]);
  publish_observations();
  return {phase_, waypoint_};
}

void WorldApp::report_progress(bool force) {
  const std::int64_t now = now_ns();
  if (!force && now - last_progress_ns_ < 1'000'000'000) return;
  const double tps = (world_.tick() - last_progress_tick_) / ((now - last_progress_ns_) / 1e9);
  spdlog::info("t={:7.2f} s | c_F to goal {:6.2f} m | {:<11} waypoint {}/{} | {:6.0f} ticks/s | distortion {:.4f}",
               world_.t(), (world_.c_F() - scenario_.def.goal).norm(), to_string(phase_), waypoint_,
               scenario_.plan.waypoints.size() - 1, tps, metrics_.distortion_now());
  last_progress_ns_ = now;
  last_progress_tick_ = world_.tick();
}

int WorldApp::run() {
  started_ns_ = now_ns();
  recorder_.event(0.0, "startup: scenario " + scenario_.def.name + ", " + std::to_string(agents_ - 1) +
                           " sheep and the sheepdog, mode " + to_string(options_.mode) + ", domain " +
                           std::to_string(options_.domain));
  if (!wait_for_agents())
    return finish(stop_requested() ? "stopped" : "startup timeout", kExitRuntime, false);
  recorder_.event(0.0, "all agents present; tick 0");
  spdlog::info("all {} agents present, running in {} mode", agents_, to_string(options_.mode));
  last_progress_ns_ = now_ns();

  const auto max_ticks = static_cast<std::uint64_t>(
      std::llround(scenario_.def.simulation.max_time / scenario_.def.simulation.dt));
  const auto period = std::chrono::nanoseconds(long(scenario_.def.simulation.dt * 1e9));
  auto next_tick = Clock::now();
  while (!stop_requested()) {
    if (options_.mode == TimeMode::Realtime) {
      std::this_thread::sleep_until(next_tick);
      next_tick += period;
    }
    if (world_.tick() >= max_ticks) {
      recorder_.row(world_, phase_, waypoint_);
      return finish("max_time reached", kExitNotReached, false);
    }
    const TickOutcome o =
        options_.mode == TimeMode::Lockstep ? collect_lockstep() : collect_realtime();
    recorder_.row(world_, o.phase, o.waypoint);
    if (o.phase == Phase::Done) return finish("goal reached", kExitGoalReached, true);
    if (o.phase == Phase::Stalled) return finish("the sheepdog stalled", kExitNotReached, false);
    const StepOutcome step = world_.step();
    for (int id = 0; id < agents_; ++id) {
      const bool hit = std::find(step.contacts.begin(), step.contacts.end(), id) != step.contacts.end();
      if (hit && !in_contact_[id]) recorder_.event(world_.t(), "contact: " + dds::agent_name(id) + " blocked");
      in_contact_[id] = hit;
    }
    metrics_.add_contacts(step.contacts);
    metrics_.record(world_);
    report_progress(false);
  }
  return finish("stopped by a signal", kExitRuntime, false);
}

int WorldApp::finish(const std::string& reason, int exit_code, bool reached) {
  const double wall_s = (now_ns() - started_ns_) / 1e9;
  if (world_.tick() > 0) report_progress(true);
  recorder_.event(world_.t(), "end: " + reason);
  msg::RunControl end;
  end.run_id(run_id_);
  end.ended(true);
  end.reason(reason);
  end.exit_code(exit_code);
  control_writer_->write(end);

  const Vec2 cf = world_.c_F();
  std::uint64_t missed = 0, rejected = 0, late = 0;
  nlohmann::json per_agent = nlohmann::json::object();
  const auto late_per_agent = inbox_.late();
  for (int id = 0; id < agents_; ++id) {
    missed += missed_[id];
    rejected += rejected_[id];
    late += late_per_agent[id];
    per_agent[dds::agent_name(id)] = {{"contacts", metrics_.contacts_per_agent().at(id)},
                                      {"commands_missed", missed_[id]},
                                      {"commands_rejected", rejected_[id]},
                                      {"commands_late", late_per_agent[id]}};
  }
  nlohmann::json s;
  s["scenario"] = scenario_.def.name;
  s["reached_goal"] = reached;
  s["end_reason"] = reason;
  s["exit_code"] = exit_code;
  s["mode"] = to_string(options_.mode);
  s["sim_time_s"] = world_.t();
  s["wall_time_s"] = wall_s;
  s["real_time_factor"] = wall_s > 0 ? world_.t() / wall_s : 0.0;
  s["ticks"] = world_.tick();
  s["dt"] = scenario_.def.simulation.dt;
  s["path_length_m"] = scenario_.plan.path_length_m;
  s["waypoints"] = scenario_.plan.waypoints.size();
  s["R_F"] = scenario_.formation.R_F;
  s["eps"] = scenario_.eps;
  s["final_c_F"] = to_json(cf);
  s["final_distance_to_goal_m"] = (cf - scenario_.def.goal).norm();
  s["cf_travel_m"] = metrics_.cf_travel_m();
  s["dog_travel_m"] = metrics_.dog_travel_m();
  s["max_distortion"] = metrics_.max_distortion();
  s["mean_distortion"] = metrics_.mean_distortion();
  s["contacts"] = metrics_.contacts();
  s["min_clearance_m"] = metrics_.min_clearance_m();
  s["min_sheep_distance_m"] = metrics_.min_sheep_distance_m();
  s["commands_missed"] = missed;
  s["commands_rejected"] = rejected;
  s["commands_late"] = late;
  s["rtt_us"] = percentiles(rtt_us_);
  s["tick_rtt_us"] = percentiles(tick_rtt_us_);
  s["agent_us"] = percentiles(agent_us_);
  s["warmup_ticks"] = kWarmupTicks;
  s["agents"] = per_agent;
  recorder_.flush();
  recorder_.summary(s);
  spdlog::info("end: {} after {:.2f} s simulated, {:.2f} s wall; outputs in {}", reason, world_.t(), wall_s,
               recorder_.dir());
  // Give the durable end announcement a moment to reach everyone before the participant goes.
  control_writer_->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  return exit_code;
}

}  // namespace herd::world
