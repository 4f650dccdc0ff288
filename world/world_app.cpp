// The world process: announces the scenario, waits for every agent, then ticks: observations
// out (with the sensing rule), commands in, Euler step, measurements, outputs.
#include "world_app.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/plan_json.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace herd::world {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
// The first ticks include discovery and page faults; like ddsperf, leave them out of latency.
constexpr std::uint64_t kWarmupTicks = 20;
// An agent that misses this many ticks in a row is treated as lost before DDS liveliness says so.
constexpr int kLostAfterMisses = 25;
// Realtime: a tick that starts this share of a period after its slot has overrun.
constexpr double kOverrunShare = 0.1;
// A missed (tick, agent) still unanswered this many ticks later is written off as lost.
constexpr std::uint64_t kLateHorizonTicks = 500;

// Fast DDS turns every participant into a client of the servers ROS_DISCOVERY_SERVER names.
std::string discovery_mode() {
  const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
  return servers && *servers ? std::string("server ") + servers + " (ROS_DISCOVERY_SERVER)"
                             : std::string("simple (multicast)");
}

nlohmann::json percentiles(const std::vector<double>& v) {
  return {{"p50", percentile(v, 50)}, {"p95", percentile(v, 95)}, {"p99", percentile(v, 99)},
          {"max", percentile(v, 100)}, {"samples", v.size()}};
}

dds::NodeOptions as_world(dds::NodeOptions o) {
  o.process = "world";
  return o;
}

// Crashes alone lose no message: the supervisor says at once whom it killed, and the world stops
// waiting for it. Only message faults and partitions make commands go missing.
bool loses_messages(const std::optional<FaultPlan>& plan) {
  return plan && (!plan->links.empty() || !plan->partitions.empty());
}

RunRecorder::Offsets offsets_of(const Checkpoint& c) { return {c.trajectory_bytes, c.latency_bytes, c.rows}; }

std::int64_t unix_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Without faults nothing is lost, and a miss could only come from a slow machine: a fixed 1 s
// keeps lockstep runs identical whatever else the machine does. Under message faults or partitions
// the deadline adapts, or lossy runs would crawl. A deadline in the scenario wins over both.
AdaptiveDeadline::Params deadline_params(const SimulationParams& sim, bool faults) {
  AdaptiveDeadline::Params p;
  p.floor_ms = 5.0;
  if (sim.deadline_ms)
    p.floor_ms = p.ceiling_ms = *sim.deadline_ms;  // a fixed deadline is one that cannot move
  else if (!faults)
    p.floor_ms = p.ceiling_ms;
  return p;
}
}  // namespace

WorldApp::WorldApp(Scenario scenario, std::string scenario_text, WorldOptions options)
    : scenario_(std::move(scenario)),
      scenario_text_(std::move(scenario_text)),
      options_(std::move(options)),
      run_id_(options_.run_id.empty() ? new_run_id() : options_.run_id),
      agents_(static_cast<int>(scenario_.formation.ids.size()) + 1),
      node_(options_.domain, "herd-world", as_world(options_.node)),
      inbox_(agents_),
      gate_(agents_, options_.node.keys.empty()),
      guard_(node_, run_id_),
      world_(scenario_),
      metrics_(world_),
      recorder_(options_.resume ? RunRecorder(options_.out_dir, offsets_of(*options_.resume))
                                : RunRecorder(options_.out_dir, scenario_)),
      state_(node_, run_id_, scenario_, options_.out_dir),
      deadline_(deadline_params(scenario_.def.simulation, loses_messages(options_.node.faults) || options_.adaptive_deadline)),
      agent_(agents_),
      in_contact_(agents_, false),
      applied_(agents_) {
  scenario_writer_ = &node_.writer<msg::ScenarioAnnouncementPubSubType>(dds::kScenarioTopic, dds::kDurableWriter);
  control_writer_ = &node_.writer<msg::RunControlPubSubType>(dds::kControlTopic, dds::kDurableWriter);
  clock_writer_ = &node_.writer<msg::ClockPubSubType>(dds::kClockTopic, dds::kClockWriter);
  for (int id = 0; id < agents_; ++id) {
    observation_writers_.push_back(
        &node_.writer<msg::ObservationPubSubType>(dds::observation_topic(id), node_.per_tick(dds::kObservationWriter)));
    auto& reader = node_.reader<msg::CommandPubSubType>(
        dds::command_topic(id), node_.per_tick(dds::kCommandReader),
        [this, id](msg::Command& c, const dds::fdds::SampleInfo& info) {
          if (c.run_id() == run_id_ && gate_.admit(id, c, info.sample_identity.writer_guid())) inbox_.deliver(c);
        });
    // An agent's command writer leaves when its participant does (closed, or its lease ran
    // out): stop waiting for it at once rather than at every deadline until it is marked lost.
    reader.on_matched = [this, id](int current, int change) {
      if (change < 0 && current == 0) inbox_.abandon(id);
      std::lock_guard<std::mutex> lock(notices_mutex_);
      liveliness_notes_.push_back({id, current > 0});
    };
  }
  node_.reader<msg::CommandPubSubType>(dds::kHelloTopic, dds::kNoticeReader,
                                       [this](msg::Command& c, const dds::fdds::SampleInfo& info) {
                                         if (c.run_id() != run_id_) return;
                                         gate_.hello(c.agent(), info.sample_identity.writer_guid());
                                         inbox_.deliver(c);
                                       });
  node_.reader<msg::FaultNoticePubSubType>(dds::kFaultNoticeTopic, dds::kNoticeReader,
                                           [this](msg::FaultNotice& n, const dds::fdds::SampleInfo&) {
                                             if (n.run_id() != run_id_) return;
                                             std::lock_guard<std::mutex> lock(notices_mutex_);
                                             fault_notices_.push_back(n);
                                           });
  observation_.run_id(run_id_);
  scenario_hash_ = text_hash(scenario_text_);
  checkpoint_every_ = std::max<std::uint64_t>(
      1, std::llround(scenario_.def.simulation.checkpoint_s / scenario_.def.simulation.dt));
  if (options_.resume) restore(*options_.resume);
}

void WorldApp::restore(const Checkpoint& c) {
  world_.restore(c.tick, c.positions, c.velocities);
  metrics_.restore(c.metrics);
  phase_ = c.phase;
  waypoint_ = c.waypoint;
  for (int id = 0; id < agents_; ++id) {
    const CheckpointAgent& a = c.agents.at(id);
    agent_[id].up = a.up;
    agent_[id].consecutive_misses = a.consecutive_misses;
    agent_[id].missed = a.missed;
    agent_[id].rejected = a.rejected;
    agent_[id].late = a.late;
    agent_[id].observations_sent = a.observations_sent;
    in_contact_[id] = a.in_contact;
  }
  for (const auto& p : c.pending) pending_[p] = true;
  lost_commands_ = c.lost_commands;
  for (const CheckpointWindow& w : c.windows) windows_.push_back({w.kind, w.process, w.from, w.to});
  deadline_.restore(c.deadline);
  ticks_overrun_ = c.ticks_overrun;
  wall_before_s_ = c.wall_s;
  ticking_before_s_ = c.ticking_s;
  startup_first_s_ = c.startup_s;
  resumes_ = c.resumes + 1;
  resumed_at_ = c.tick;
  // The round trips measured so far are in latency.csv, which the recorder cut back to the
  // checkpoint; a checkpoint that carried them would grow with the run.
  LatencySamples l = recount_latency((std::filesystem::path(options_.out_dir) / "latency.csv").string(), kWarmupTicks);
  rtt_us_ = std::move(l.rtt_us);
  agent_us_ = std::move(l.agent_us);
  tick_rtt_us_ = std::move(l.tick_rtt_us);
  // The summary of the world that died (or of herd run's failure) is not this run's end.
  std::filesystem::remove(std::filesystem::path(options_.out_dir) / "summary.json");
}

void WorldApp::note_resume(const Checkpoint& c) {
  const double ago_s = (unix_ms() - c.written_unix_ms) / 1e3;
  char line[400];
  if (recorder_.rows_cut() > 0)
    std::snprintf(line, sizeof line,
                  "resume: a new world goes on from the checkpoint of tick %llu (t=%.2f s, written %.1f s of wall "
                  "time ago); the world before reached t=%.2f s: its %llu rows after the checkpoint are computed "
                  "again (resume %d of this run)",
                  static_cast<unsigned long long>(c.tick), c.t, ago_s, recorder_.cut_until_t(),
                  static_cast<unsigned long long>(recorder_.rows_cut()), resumes_);
  else
    std::snprintf(line, sizeof line,
                  "resume: a new world goes on from the checkpoint of tick %llu (t=%.2f s, written %.1f s of wall "
                  "time ago); the world before wrote no row after it (resume %d of this run)",
                  static_cast<unsigned long long>(c.tick), c.t, ago_s, resumes_);
  recorder_.event(world_.t(), line);
  spdlog::info("{}", line);
  // On the simulated clock the world was away from the checkpoint to where it had got.
  windows_.push_back({"crash", "world", c.t, std::max(c.t, recorder_.cut_until_t())});
}

void WorldApp::write_checkpoint() {
  const std::int64_t start = now_ns();
  Checkpoint c;
  c.scenario = scenario_.def.name;
  c.scenario_hash = scenario_hash_;
  c.run_id = run_id_;
  c.mode = to_string(options_.mode);
  c.tick = world_.tick();
  c.t = world_.t();
  c.positions = world_.positions();
  c.velocities = world_.velocities();
  c.phase = phase_;
  c.waypoint = waypoint_;
  c.metrics = metrics_.state();
  for (int id = 0; id < agents_; ++id) {
    const Agent& a = agent_[id];
    c.agents.push_back({a.up, a.consecutive_misses, a.missed, a.rejected, a.late, a.observations_sent,
                        static_cast<bool>(in_contact_[id])});
  }
  for (const auto& [p, missing] : pending_) c.pending.push_back(p);
  c.lost_commands = lost_commands_;
  for (const FaultWindow& w : windows_) c.windows.push_back({w.kind, w.process, w.from, w.to});
  c.deadline = deadline_.state();
  c.ticks_overrun = ticks_overrun_;
  const RunRecorder::Offsets at = recorder_.offsets();
  c.trajectory_bytes = at.trajectory_bytes;
  c.latency_bytes = at.latency_bytes;
  c.rows = at.rows;
  c.wall_s = wall_before_s_ + (start - started_ns_) / 1e9;
  c.ticking_s = ticking_before_s_ + (ticking_ns_ ? (start - ticking_ns_) / 1e9 : 0.0);
  c.startup_s = startup_first_s_ ? *startup_first_s_ : (ticking_ns_ - started_ns_) / 1e9;
  c.written_unix_ms = unix_ms();
  c.resumes = resumes_;
  herd::write_checkpoint(checkpoint_path(options_.out_dir), c);
  checkpoint_us_.push_back((now_ns() - start) / 1e3);
}

void WorldApp::announce() {
  msg::ScenarioAnnouncement a;
  a.run_id(run_id_);
  a.source(scenario_.def.source);
  a.yaml(scenario_text_);
  a.world_sent_ns(now_ns());
  scenario_writer_->write(a);
  last_announce_ns_ = now_ns();
}

bool WorldApp::wait_for_agents() {
  const auto deadline = Clock::now() + std::chrono::milliseconds(long(options_.startup_timeout_s * 1000));
  std::vector<bool> hello(agents_, false);
  while (!stop_requested() && !guard_.rival()) {
    // Re-announce: a late joiner sometimes misses the transient-local sample.
    if (now_ns() - last_announce_ns_ > 1'000'000'000) announce();
    const std::vector<bool> fresh = inbox_.take_hellos();
    std::vector<std::string> missing;
    for (int id = 0; id < agents_; ++id) {
      if (!agent_[id].up) continue;  // a resumed world waits for those up at the checkpoint
      hello[id] = hello[id] || fresh[id];
      if (!hello[id] || observation_writers_[id]->matched().current() == 0) missing.push_back(dds::agent_name(id));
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

void WorldApp::publish_observations() {
  tick_sent_ns_ = now_ns();
  observation_.tick(world_.tick());
  observation_.t(world_.t());
  for (int id = 0; id < agents_; ++id) {
    if (id == kSheepdogId) {
      dds::fill_sheepdog_observation(world_, observation_);
      observation_.resume_phase(static_cast<std::uint8_t>(phase_));
      observation_.resume_waypoint(static_cast<std::uint32_t>(waypoint_));
    } else {
      dds::fill_sheep_observation(world_.observe_sheep(id), observation_);
    }
    observation_.seq(++agent_[id].observations_sent);
    observation_.world_sent_ns(now_ns());
    observation_writers_[id]->write(observation_);
  }
}

void WorldApp::publish_clock() {
  msg::Clock c;
  c.run_id(run_id_);
  c.tick(world_.tick());
  c.t(world_.t());
  clock_writer_->write(c);
}

void WorldApp::account(int id, const Inbox::Arrival& arrival, const char* status) {
  const msg::Command& c = arrival.command;
  const double rtt = (arrival.arrived_ns - c.world_sent_ns()) / 1e3;
  const double agent = (c.agent_sent_ns() - c.agent_recv_ns()) / 1e3;
  deadline_.add_rtt_us(rtt);
  if (c.tick() >= kWarmupTicks) {
    rtt_us_.push_back(rtt);
    agent_us_.push_back(agent);
  }
  recorder_.latency(c.tick(), dds::agent_name(id), rtt, agent, status);
}

void WorldApp::apply(int id, const Inbox::Arrival& arrival) {
  const msg::Command& c = arrival.command;
  Agent& a = agent_[id];
  a.consecutive_misses = 0;
  if (!a.up) mark_up(id, "its commands arrive again");
  if (!world_.set_command(id, dds::from_msg(c.velocity()))) {
    ++a.rejected;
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

void WorldApp::mark_down(int id, const std::string& why) {
  Agent& a = agent_[id];
  if (!a.up) return;
  a.up = false;
  // A lost agent's body stays where it is.
  world_.set_command(id, Vec2::Zero());
  recorder_.event(world_.t(), "agent lost: " + dds::agent_name(id) + " (" + why + ")");
  spdlog::warn("t={:.2f} agent lost: {} ({})", world_.t(), dds::agent_name(id), why);
}

void WorldApp::mark_up(int id, const std::string& why) {
  Agent& a = agent_[id];
  if (a.up) return;
  a.up = true;
  a.consecutive_misses = 0;
  recorder_.event(world_.t(), "agent back: " + dds::agent_name(id) + " (" + why + ")");
  spdlog::info("t={:.2f} agent back: {} ({})", world_.t(), dds::agent_name(id), why);
}

void WorldApp::handle_notices() {
  std::deque<LivelinessNote> notes;
  std::deque<msg::FaultNotice> faults;
  {
    std::lock_guard<std::mutex> lock(notices_mutex_);
    notes.swap(liveliness_notes_);
    faults.swap(fault_notices_);
  }
  for (const LivelinessNote& n : notes) {
    recorder_.event(world_.t(), "liveliness: " + dds::agent_name(n.agent) + (n.alive ? " is alive" : " lost"));
    if (!n.alive) mark_down(n.agent, "its DDS participant left");
  }
  for (const msg::FaultNotice& f : faults) {
    recorder_.event(world_.t(), "fault injected at t=" + std::to_string(f.t()) + ": " + f.kind() + " " + f.process());
    if (f.kind() == "crash" || f.kind() == "partition") windows_.push_back({f.kind(), f.process(), f.t(), -1.0});
    const std::string opens = f.kind() == "restart" ? "crash" : (f.kind() == "heal" ? "partition" : "");
    for (FaultWindow& w : windows_)
      if (w.kind == opens && w.process == f.process() && w.to < 0) w.to = f.t();
    if (f.kind() == "crash")
      for (int id = 0; id < agents_; ++id)
        if (dds::agent_name(id) == f.process()) mark_down(id, "killed by the supervisor");
  }
  // A restarted agent says hello again once it has the scenario and its endpoints.
  const std::vector<bool> hello = inbox_.take_hellos();
  for (int id = 0; id < agents_; ++id)
    if (hello[id] && !agent_[id].up) mark_up(id, "hello after a restart");
  if (now_ns() - last_announce_ns_ > 1'000'000'000) announce();
  report_foreign(false);
}

int WorldApp::leave_for(const std::string& rival) {
  spdlog::error("{}", rival);
  announce();  // once more, so that the other world learns of this run too, and leaves as well
  if (!guard_.tell_rival(*scenario_writer_, std::chrono::seconds(5)))
    spdlog::warn("the other run's world did not acknowledge this run's announcement within 5 s");
  return finish(rival, kExitRuntime, false);
}

void WorldApp::report_foreign(bool all) {
  for (const std::string& line : gate_.take_reports(all)) {
    recorder_.event(world_.t(), line);
    spdlog::warn("t={:.2f} {}", world_.t(), line);
  }
}

void WorldApp::collect_lockstep() {
  std::vector<bool> waiting(agents_);
  for (int id = 0; id < agents_; ++id) waiting[id] = agent_[id].up;
  inbox_.expect(world_.tick(), waiting);
  publish_observations();
  inbox_.wait_all(Clock::now() + std::chrono::microseconds(long(deadline_.deadline_ms() * 1000)));
  const auto arrivals = inbox_.take_expected();
  std::int64_t last = 0;
  bool all = true;
  for (int id = 0; id < agents_; ++id) {
    if (arrivals[id]) {
      account(id, *arrivals[id], "ok");
      apply(id, *arrivals[id]);
      last = std::max(last, arrivals[id]->arrived_ns);
      continue;
    }
    if (!agent_[id].up) continue;
    all = false;
    Agent& a = agent_[id];
    ++a.missed;
    pending_[{world_.tick(), id}] = true;
    if (scenario_.def.simulation.miss_policy == MissPolicy::Zero) world_.set_command(id, Vec2::Zero());
    // else: the previous command is held; WorldModel keeps the last velocity it accepted.
    if (a.missed <= 20 || a.missed % 100 == 0)
      recorder_.event(world_.t(), "missed: no command from " + dds::agent_name(id) + " for tick " +
                                      std::to_string(world_.tick()) + " within " +
                                      std::to_string(deadline_.deadline_ms()) + " ms (" + std::to_string(a.missed) +
                                      " so far)");
    if (++a.consecutive_misses >= kLostAfterMisses)
      mark_down(id, std::to_string(kLostAfterMisses) + " ticks in a row without a command");
  }
  if (all && last > 0 && world_.tick() >= kWarmupTicks) tick_rtt_us_.push_back((last - tick_sent_ns_) / 1e3);
  for (const Inbox::Arrival& late : inbox_.take_late()) {
    const int id = late.command.agent();
    account(id, late, "late");
    ++agent_[id].late;
    pending_.erase({late.command.tick(), id});
  }
  settle_pending(false);
}

void WorldApp::settle_pending(bool all) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (!all && it->first.first + kLateHorizonTicks > world_.tick()) break;  // ordered by tick
    recorder_.latency(it->first.first, dds::agent_name(it->first.second), -1, -1, "lost");
    ++lost_commands_;
    it = pending_.erase(it);
  }
}

void WorldApp::note_tick_start(double late_us, double period_us) {
  if (world_.tick() < kWarmupTicks) return;
  tick_lateness_us_.push_back(late_us);
  if (late_us > kOverrunShare * period_us) ++ticks_overrun_;
}

void WorldApp::collect_realtime() {
  const auto arrivals = inbox_.take_newest();
  for (int id = 0; id < agents_; ++id)
    if (arrivals[id]) {
      account(id, *arrivals[id], "ok");
      apply(id, *arrivals[id]);
      applied_[id] = {arrivals[id]->command.tick(), arrivals[id]->command.world_sent_ns()};
    }
  // How old each command in force is: the observation it answers was sent that long ago.
  const std::int64_t now = now_ns();
  if (world_.tick() >= kWarmupTicks)
    for (int id = 0; id < agents_; ++id)
      if (agent_[id].up && applied_[id].sent_ns > 0) {
        command_age_ms_.push_back((now - applied_[id].sent_ns) / 1e6);
        command_age_ticks_.push_back(double(world_.tick() - applied_[id].tick));
      }
  inbox_.take_late();  // in realtime every newest command counts; nothing is late
  publish_observations();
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
  if (options_.resume) note_resume(*options_.resume);
  recorder_.event(world_.t(), std::string(options_.resume ? "restart" : "startup") + ": scenario " + scenario_.def.name + ", " + std::to_string(agents_ - 1) +
                           " sheep and the sheepdog, mode " + to_string(options_.mode) + ", qos " +
                           options_.node.qos + ", domain " + std::to_string(options_.domain) +
                           ", transport " + (options_.node.faults ? "udp" : options_.node.transport) +
                           (options_.node.faults ? ", fault plan in force" : "") +
                           (options_.node.keys.empty() ? "" : ", DDS Security"));
  recorder_.event(world_.t(), "discovery: " + discovery_mode());
  announce();
  if (!wait_for_agents()) {
    if (const auto rival = guard_.rival()) return leave_for(*rival);
    return finish(stop_requested() ? "stopped" : "startup timeout", kExitRuntime, false);
  }
  if (options_.resume)
    recorder_.event(world_.t(), "all agents present again; going on at tick " + std::to_string(world_.tick()));
  else
    recorder_.event(0.0, "all agents present; tick 0");
  if (options_.node.faults && !options_.node.faults->links.empty()) {
    dds::arm_message_faults();
    recorder_.event(world_.t(), "message faults in force from tick " + std::to_string(world_.tick()) +
                                    " (discovery and startup were spared)");
  }
  ticking_ns_ = now_ns();
  spdlog::info("all {} agents present, running in {} mode", agents_, to_string(options_.mode));
  last_progress_ns_ = now_ns();
  last_progress_tick_ = world_.tick();

  const auto max_ticks = static_cast<std::uint64_t>(
      std::llround(scenario_.def.simulation.max_time / scenario_.def.simulation.dt));
  const auto period = std::chrono::nanoseconds(long(scenario_.def.simulation.dt * 1e9));
  auto next_tick = Clock::now();
  while (!stop_requested()) {
    if (options_.mode == TimeMode::Realtime) {
      std::this_thread::sleep_until(next_tick);
      note_tick_start(std::chrono::duration<double, std::micro>(Clock::now() - next_tick).count(),
                      std::chrono::duration<double, std::micro>(period).count());
      next_tick += period;  // a late tick does not move the grid: the next one comes sooner
    }
    handle_notices();
    if (const auto rival = guard_.rival()) return leave_for(*rival);
    // Before the clock: a crash the supervisor makes on this tick's clock finds it on disk.
    if (world_.tick() % checkpoint_every_ == 0 && (world_.tick() > resumed_at_ || !options_.resume))
      write_checkpoint();
    if (world_.tick() % 10 == 0) publish_clock();
    if (world_.tick() >= max_ticks) {
      recorder_.row(world_, phase_, waypoint_);
      return finish("max_time reached", kExitNotReached, false);
    }
    if (options_.mode == TimeMode::Lockstep)
      collect_lockstep();
    else
      collect_realtime();
    recorder_.row(world_, phase_, waypoint_);
    if (state_.due()) state_.publish(world_, phase_, waypoint_, metrics_.distortion_now(), agent_, windows_);
    if (phase_ == Phase::Done) return finish("goal reached", kExitGoalReached, true);
    if (phase_ == Phase::Stalled) return finish("the sheepdog stalled", kExitNotReached, false);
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

nlohmann::json WorldApp::link_summary() const {
  std::uint64_t obs_sent = 0, obs_received = 0, obs_lost = 0, cmd_received = 0, cmd_lost = 0, late = 0;
  const auto counts = inbox_.link_counts();
  for (int id = 0; id < agents_; ++id) {
    obs_sent += agent_[id].observations_sent;
    obs_received += counts[id].observations.received();
    obs_lost += counts[id].observations.lost();
    cmd_received += counts[id].commands.received();
    cmd_lost += counts[id].commands.lost();
    late += agent_[id].late;
  }
  const std::uint64_t cmd_sent = cmd_received + cmd_lost;
  auto ratio = [](std::uint64_t lost, std::uint64_t sent) { return sent ? double(lost) / sent : 0.0; };
  return {{"observation", {{"sent", obs_sent}, {"received", obs_received}, {"lost", obs_lost},
                           {"loss_ratio", ratio(obs_lost, obs_sent)}}},
          {"command", {{"sent", cmd_sent}, {"received", cmd_received}, {"lost", cmd_lost}, {"late", late},
                       {"loss_ratio", ratio(cmd_lost, cmd_sent)}, {"rtt_us", percentiles(rtt_us_)}}}};
}

int WorldApp::finish(const std::string& reason, int exit_code, bool reached) {
  const double wall_s = (now_ns() - started_ns_) / 1e9;
  const double ticking_s = ticking_ns_ ? (now_ns() - ticking_ns_) / 1e9 : 0.0;
  if (world_.tick() > 0) report_progress(true);
  handle_notices();
  settle_pending(true);
  report_foreign(true);
  recorder_.event(world_.t(), "end: " + reason);
  state_.publish(world_, phase_, waypoint_, metrics_.distortion_now(), agent_, windows_);  // the last state
  msg::RunControl end;
  end.run_id(run_id_);
  end.ended(true);
  end.reason(reason);
  end.exit_code(exit_code);
  control_writer_->write(end);
  publish_clock();

  std::uint64_t missed = 0, rejected = 0, late = 0;
  nlohmann::json per_agent = nlohmann::json::object();
  const auto counts = inbox_.link_counts();
  for (int id = 0; id < agents_; ++id) {
    const Agent& a = agent_[id];
    missed += a.missed;
    rejected += a.rejected;
    late += a.late;
    per_agent[dds::agent_name(id)] = {{"contacts", metrics_.contacts_per_agent().at(id)},
                                      {"commands_missed", a.missed},
                                      {"commands_rejected", a.rejected},
                                      {"commands_late", a.late},
                                      {"commands_lost", counts[id].commands.lost()},
                                      {"observations_lost", counts[id].observations.lost()}};
  }
  nlohmann::json windows = nlohmann::json::array();
  for (const FaultWindow& w : windows_)
    windows.push_back({{"kind", w.kind}, {"process", w.process}, {"from", w.from}, {"to", w.to < 0 ? world_.t() : w.to}});

  nlohmann::json s;
  s["scenario"] = scenario_.def.name;
  s["reached_goal"] = reached;
  s["end_reason"] = reason;
  s["exit_code"] = exit_code;
  s["mode"] = to_string(options_.mode);
  s["qos"] = options_.node.qos;
  s["transport"] = options_.node.faults ? "udp+faults" : options_.node.transport;
  s["discovery"] = discovery_mode();
  s["miss_policy"] = to_string(scenario_.def.simulation.miss_policy);
  s["deadline_ms"] = deadline_.deadline_ms();
  s["deadline"] = scenario_.def.simulation.deadline_ms || !(loses_messages(options_.node.faults) || options_.adaptive_deadline)
                      ? "fixed"
                      : "adaptive";
  s.update(outcome_figures(scenario_, world_, metrics_));
  // A resumed run counts the wall time of every world it had; the ticks between the last
  // checkpoint and a crash are ticked twice, so its real-time factor is a little lower.
  s["wall_time_s"] = wall_before_s_ + wall_s;
  s["startup_s"] = startup_first_s_ ? *startup_first_s_ : (ticking_ns_ ? (ticking_ns_ - started_ns_) / 1e9 : wall_s);
  const double ticking_all_s = ticking_before_s_ + ticking_s;
  s["real_time_factor"] = ticking_all_s > 0 ? world_.t() / ticking_all_s : 0.0;
  s["resumes"] = resumes_;
  s["checkpoint"] = {{"every_s", scenario_.def.simulation.checkpoint_s},
                     {"every_ticks", checkpoint_every_},
                     {"file", checkpoint_path(options_.out_dir)},
                     {"written", checkpoint_us_.size()},
                     {"write_us", percentiles(checkpoint_us_)},
                     {"cost_per_tick_us", checkpoint_us_.empty() ? 0.0
                                                                  : std::accumulate(checkpoint_us_.begin(),
                                                                                    checkpoint_us_.end(), 0.0) /
                                                                        checkpoint_us_.size() / checkpoint_every_}};
  s["commands_missed"] = missed;
  s["commands_rejected"] = rejected;
  s["commands_late"] = late;
  s["commands_unanswered"] = lost_commands_;
  s["foreign_commands"] = gate_.foreign_commands();
  s["secure"] = !options_.node.keys.empty();
  s["rtt_us"] = percentiles(rtt_us_);
  s["tick_rtt_us"] = percentiles(tick_rtt_us_);
  s["agent_us"] = percentiles(agent_us_);
  s["warmup_ticks"] = kWarmupTicks;
  s["links"] = link_summary();
  if (options_.mode == TimeMode::Realtime)
    s["realtime"] = {{"period_ms", scenario_.def.simulation.dt * 1e3},
                     {"ticks_overrun", ticks_overrun_},
                     {"overrun_ratio", tick_lateness_us_.empty() ? 0.0 : double(ticks_overrun_) / tick_lateness_us_.size()},
                     {"overrun_means", "the tick started more than " + std::to_string(int(kOverrunShare * 100)) +
                                           " % of a period after its slot on the wall clock"},
                     {"tick_lateness_us", percentiles(tick_lateness_us_)},
                     {"command_age_ms", percentiles(command_age_ms_)},
                     {"command_age_ticks", percentiles(command_age_ticks_)}};
  s["fault_windows"] = windows;
  s["agents"] = per_agent;
  recorder_.flush();
  recorder_.summary(s);
  spdlog::info("end: {} after {:.2f} s simulated, {:.2f} s wall; outputs in {}", reason, world_.t(), wall_s,
               recorder_.dir());
  // Give the durable end announcement a moment to reach everyone before the participant goes.
  // Under message loss the repair can take a few heartbeats.
  control_writer_->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  return exit_code;
}

}  // namespace herd::world
