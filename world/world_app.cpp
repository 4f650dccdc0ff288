// The world process: startup (endpoints, announcement, waiting for every agent) and the tick loop.
#include "world_app.hpp"

#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

namespace herd::world {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
dds::NodeOptions as_world(dds::NodeOptions o) {
  o.process = "world";
  o.is_hub = !o.hub.empty();  // under the star the world's participant is the one all others find
  return o;
}

RunRecorder::Offsets offsets_of(const Checkpoint& c) { return {c.trajectory_bytes, c.latency_bytes, c.rows}; }

// Crashes alone lose no message: the supervisor says at once whom it killed, and the world stops
// waiting for it. Only message faults and partitions make commands go missing.
bool loses_messages(const std::optional<FaultPlan>& plan) {
  return plan && (has_wall_links(*plan) || !plan->partitions.empty());
}

// Without faults nothing is lost, and a miss could only come from a slow machine: a fixed 1 s
// keeps lockstep runs identical whatever else the machine does. Under message faults or partitions
// the deadline adapts, or lossy runs would crawl. A deadline in the scenario wins over both.
AdaptiveDeadline::Params deadline_params(const SimulationParams& sim, bool adapt) {
  AdaptiveDeadline::Params p;
  p.floor_ms = 5.0;
  if (sim.deadline_ms)
    p.floor_ms = p.ceiling_ms = *sim.deadline_ms;  // a fixed deadline is one that cannot move
  else if (!adapt)
    p.floor_ms = p.ceiling_ms;
  return p;
}

// Under a reliable QoS set nothing is lost for good: the fixed deadline waits for the repair, so
// what arrives does not depend on the machine. Best effort gives up on a sample at the adaptive
// deadline, or lossy runs would crawl.
bool adapts(const Scenario& s, const WorldOptions& o) {
  const bool repaired = sim_delivery(o.node.qos) == SimDelivery::Reliable && o.mode == TimeMode::Lockstep;
  return !s.def.simulation.deadline_ms && ((loses_messages(o.node.faults) && !repaired) || o.adaptive_deadline);
}

// Crashes and partitions of agents at planned ticks: in lockstep, where ticks are the clock.
bool schedules(const WorldOptions& o) {
  return o.mode == TimeMode::Lockstep && o.node.faults && !FaultSchedule(*o.node.faults, 1.0).empty();
}
}  // namespace

WorldApp::WorldApp(Scenario scenario, std::string scenario_text, WorldOptions options)
    : scenario_(std::move(scenario)),
      scenario_text_(std::move(scenario_text)),
      options_(std::move(options)),
      run_id_(options_.run_id.empty() ? new_run_id() : options_.run_id),
      agents_(static_cast<int>(scenario_.formation.ids.size()) + 1),
      inbox_(agents_),
      gate_(agents_, options_.node.keys.empty()),
      node_(options_.domain, "herd-world", as_world(options_.node)),
      guard_(node_, run_id_),
      recorder_(options_.resume ? RunRecorder(options_.out_dir, offsets_of(*options_.resume))
                                : RunRecorder(options_.out_dir, scenario_)),
      engine_(scenario_, &recorder_),
      ledger_(agents_),
      latency_(agents_),
      deadline_(deadline_params(scenario_.def.simulation, adapts(scenario_, options_))),
      state_(node_, run_id_, scenario_, options_.out_dir) {
  open_endpoints();
  observation_.run_id(run_id_);
  if (options_.node.faults && has_simulated_links(*options_.node.faults)) {
    engine_.simulate(*options_.node.faults, sim_delivery(options_.node.qos));
    sim_observations_.resize(agents_);
    shown_state_tick_.assign(agents_, 0);
  }
  if (schedules(options_)) {
    schedule_.emplace(*options_.node.faults, scenario_.def.simulation.dt);
    planned_down_.assign(agents_, false);
    planned_hello_.assign(agents_, false);
  }
  scenario_hash_ = text_hash(scenario_text_);
  checkpoint_every_ = std::max<std::uint64_t>(
      1, std::llround(scenario_.def.simulation.checkpoint_s / scenario_.def.simulation.dt));
  if (options_.resume) restore(*options_.resume);
}

void WorldApp::open_endpoints() {
  writers_.scenario = &node_.writer<msg::ScenarioAnnouncementPubSubType>(dds::kScenarioTopic, dds::kDurableWriter);
  writers_.control = &node_.writer<msg::RunControlPubSubType>(dds::kControlTopic, dds::kDurableWriter);
  writers_.clock = &node_.writer<msg::ClockPubSubType>(dds::kClockTopic, dds::kClockWriter);
  for (int id = 0; id < agents_; ++id) {
    writers_.observation.push_back(
        &node_.writer<msg::ObservationPubSubType>(dds::observation_topic(id), node_.per_tick(dds::kObservationWriter)));
    // An agent's command writer leaves when its participant does (closed, or its lease ran
    // out): stop waiting for it at once rather than at every deadline until it is marked lost.
    writers_.command.push_back(&node_.reader<msg::CommandPubSubType>(
        dds::command_topic(id), node_.per_tick(dds::kCommandReader),
        [this, id](msg::Command& c, const dds::fdds::SampleInfo& info) {
          if (c.run_id() == run_id_ && gate_.admit(id, c, info.sample_identity.writer_guid())) inbox_.deliver(c);
        },
        [this, id](int current, int change) {
          if (change < 0 && current == 0) inbox_.abandon(id);
          if (change > 0) inbox_.rejoined(id);
          notices_.liveliness(id, current > 0);
        }));
  }
  node_.reader<msg::HelloPubSubType>(dds::kHelloTopic, dds::kNoticeReader,
                                     [this](msg::Hello& h, const dds::fdds::SampleInfo& info) {
                                       if (h.run_id() != run_id_) return;
                                       if (h.agent() < 0 || h.agent() >= agents_) {
                                         notices_.unknown(h.agent());
                                         return;
                                       }
                                       if (h.protocol_version() != msg::HERD_PROTOCOL_VERSION) {
                                         notices_.refused(h.agent(), h.protocol_version());
                                         return;
                                       }
                                       gate_.hello(h.agent(), info.sample_identity.writer_guid());
                                       inbox_.hello(h.agent());
                                     });
  node_.reader<msg::FaultNoticePubSubType>(dds::kFaultNoticeTopic, dds::kNoticeReader,
                                           [this](msg::FaultNotice& n, const dds::fdds::SampleInfo&) {
                                             if (n.run_id() == run_id_) notices_.fault(n);
                                           });
}

void WorldApp::announce() {
  msg::ScenarioAnnouncement a;
  a.run_id(run_id_);
  a.source(scenario_.def.source);
  a.yaml(scenario_text_);
  a.world_sent_ns(now_ns());
  a.protocol_version(msg::HERD_PROTOCOL_VERSION);
  sent(writers_.scenario->write(a), *writers_.scenario, "scenario announcement");
  wall_.last_announce_ns = now_ns();
}

bool WorldApp::wait_for_agents() {
  const auto deadline = Clock::now() + std::chrono::milliseconds(long(options_.startup_timeout_s * 1000));
  std::vector<bool> hello(agents_, false);
  while (!stop_requested() && !guard_.rival()) {
    // Re-announce: a late joiner sometimes misses the transient-local sample.
    if (now_ns() - wall_.last_announce_ns > 1'000'000'000) announce();
    report_hellos();  // refused and unknown ones at once: they may be why an agent is missing
    const std::vector<bool> fresh = inbox_.take_hellos();
    std::vector<std::string> missing;
    for (int id = 0; id < agents_; ++id) {
      if (!ledger_.agent(id).up) continue;  // a resumed world waits for those up at the checkpoint
      hello[id] = hello[id] || fresh[id];
      if (!hello[id] || writers_.observation[id]->matched().current() == 0) missing.push_back(agent_name(id));
    }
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

void WorldApp::announce_state(msg::RunState state, const RunEnding& ending) {
  msg::RunControl c;
  c.run_id(run_id_);
  c.state(state);
  c.tick(tick());
  c.reason(ending.reason);
  c.exit_code(ending.exit_code);
  sent(writers_.control->write(c), *writers_.control, "run state");
}

int WorldApp::run() {
  try {
    wall_.started_ns = now_ns();
    if (options_.resume) note_resume(*options_.resume);
    recorder_.event(t(), std::string(options_.resume ? "restart" : "startup") + ": scenario " + scenario_.def.name +
                             ", " + std::to_string(agents_ - 1) + " sheep and the sheepdog, mode " +
                             to_string(options_.mode) + ", qos " + options_.node.qos + ", domain " +
                             std::to_string(options_.domain) + ", transport " +
                             (wire_faults() ? "udp" : options_.node.transport) +
                             (options_.node.faults ? ", fault plan in force" : "") +
                             (engine_.simulated() ? ", links in simulated time" : "") +
                             (options_.node.keys.empty() ? "" : ", DDS Security"));
    recorder_.event(t(), "discovery: " + transport_summary().value("discovery", std::string()));
    announce();
    announce_state(msg::RUN_WAITING);
    if (!wait_for_agents()) {
      if (const auto rival = guard_.rival()) return leave_for(*rival);
      return finish_failed(stop_requested() ? "stopped" : "startup timeout");
    }
    return start_ticking();
  } catch (const WriteError& e) {
    // The outputs cannot be trusted any more: say so wherever it can still be said.
    spdlog::error("{}", e.what());
    return finish_failed("an output could not be written: " + std::string(e.what()));
  }
}

int WorldApp::start_ticking() {
  if (options_.resume)
    recorder_.event(t(), "all agents present again; going on at tick " + std::to_string(tick()));
  else
    recorder_.event(0.0, "all agents present; tick 0");
  if (options_.node.faults && has_wall_links(*options_.node.faults)) {
    dds::arm_message_faults();
    recorder_.event(t(), "message faults in force from tick " + std::to_string(tick()) +
                             " (discovery and startup were spared)");
  }
  wall_.ticking_ns = now_ns();
  announce_state(msg::RUN_TICKING);
  spdlog::info("all {} agents present, running in {} mode", agents_, to_string(options_.mode));
  wall_.last_progress_ns = now_ns();
  wall_.last_progress_tick = tick();
  return tick_loop();
}

int WorldApp::tick_loop() {
  const auto period = std::chrono::nanoseconds(long(scenario_.def.simulation.dt * 1e9));
  auto next_tick = Clock::now();
  while (!stop_requested()) {
    if (options_.mode == TimeMode::Realtime) {
      std::this_thread::sleep_until(next_tick);
      latency_.tick_started(tick(), std::chrono::duration<double, std::micro>(Clock::now() - next_tick).count(),
                            std::chrono::duration<double, std::micro>(period).count());
      next_tick += period;  // a late tick does not move the grid: the next one comes sooner
    }
    handle_notices();
    if (const auto rival = guard_.rival()) return leave_for(*rival);
    // Before the clock: a crash the supervisor makes on this tick's clock finds it on disk.
    if (tick() % checkpoint_every_ == 0 && (tick() > resumed_.at_tick || !options_.resume)) write_checkpoint();
    if (tick() % 10 == 0 || (schedule_ && schedule_->has_change(tick()))) publish_clock();
    apply_schedule();
    if (const auto end = engine_.begin_tick()) return finish(ending_of(*end));
    if (options_.mode == TimeMode::Lockstep && engine_.simulated())
      collect_simulated();
    else if (options_.mode == TimeMode::Lockstep)
      collect_lockstep();
    else
      collect_realtime();
    if (const auto end = engine_.close_tick()) return finish(ending_of(*end));
    if (state_.due()) state_.publish(world(), engine_.phase(), engine_.waypoint(), engine_.metrics().distortion_now(),
                                     ledger_.state().agents, windows_);
    engine_.advance();
    report_progress(false);
  }
  return finish_failed("stopped by a signal");
}

}  // namespace herd::world
