// What every agent process does around its law: get the scenario, say hello, answer each
// observation with a command, and leave when the world announces the end.
#include "herd/dds/agent_session.hpp"

#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <algorithm>
#include <thread>

namespace herd::dds {

using namespace std::chrono_literals;

namespace {
NodeOptions named(NodeOptions options, const std::string& process) {
  options.process = process;
  return options;
}
}  // namespace

AgentSession::AgentSession(int domain, int agent_id, NodeOptions options)
    : agent_id_(agent_id),
      name_(agent_name(agent_id)),
      domain_(domain),
      node_(domain, "herd-" + name_, named(std::move(options), agent_name(agent_id))) {
  scenario_reader_ = &node_.reader<msg::ScenarioAnnouncementPubSubType>(
      kScenarioTopic, kDurableReader, [this](msg::ScenarioAnnouncement& a, const fdds::SampleInfo&) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          announced_runs_.insert(a.run_id());
          if (!announcement_ && (wanted_run_.empty() || a.run_id() == wanted_run_)) announcement_ = a;
        }
        announced_.notify_all();
      });
  node_.reader<msg::RunControlPubSubType>(
      kControlTopic, kDurableReader, [this](msg::RunControl& c, const fdds::SampleInfo& info) {
        if (c.state() != msg::RUN_ENDED) return;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (c.run_id() != run_id_) return;
          const ParticipantPrefix writer = info.sample_identity.writer_guid().guidPrefix;
          // The world announces the end a second time once every reader acknowledged the first.
          if (ended_ && ending_world_ == writer) {
            closed_ = true;
          } else {
            spdlog::info("the world ended the run: {}", c.reason());
            ending_world_ = writer;
            ended_ = true;
          }
        }
        closed_cv_.notify_all();
      });
}

void AgentSession::accept_only_run(const std::string& run_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_run_ = run_id;
  if (announcement_ && announcement_->run_id() != run_id) announcement_.reset();
}

const Scenario& AgentSession::wait_for_scenario(std::chrono::milliseconds timeout,
                                                std::chrono::milliseconds waited_before) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::optional<msg::ScenarioAnnouncement> a;
  while (!a) {
    if (stop_requested()) throw DdsError("stopped while waiting for the scenario");
    if (std::chrono::steady_clock::now() > deadline)
      throw DdsError("no scenario announced on " + kScenarioTopic +
                     (wanted_run_.empty() ? "" : " for run " + wanted_run_) + " within " +
                     fmt::format("{:g}", (timeout + waited_before).count() / 1e3) + " s (" +
                     (scenario_reader_->matched().current() == 0
                          ? "no world found on this domain: is herd-world running, and is discovery reaching it?"
                          : "a world is matched but announced no scenario for this run") +
                     ")");
    // Woken by the announcement; the timeout only bounds how late a stop signal is seen.
    std::unique_lock<std::mutex> lock(mutex_);
    announced_.wait_for(lock, 200ms, [this] { return announcement_.has_value(); });
    a = announcement_;
  }
  if (wanted_run_.empty()) {
    choose_run(std::chrono::steady_clock::now() + kRunSettle);
    std::lock_guard<std::mutex> lock(mutex_);
    a = announcement_;
  }
  if (a->protocol_version() != msg::HERD_PROTOCOL_VERSION)
    throw DdsError("the world of run " + a->run_id() + " speaks protocol version " +
                   std::to_string(a->protocol_version()) + ", this agent " + std::to_string(msg::HERD_PROTOCOL_VERSION));
  scenario_ = std::make_unique<Scenario>(build_scenario(parse_scenario(a->yaml(), a->source())));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run_id_ = a->run_id();
  }
  if (agent_id_ != 0 && scenario_->formation.index_of(agent_id_) < 0)
    throw ScenarioError(a->source(), "formation.sheep",
                        "scenario '" + scenario_->def.name + "' has no sheep " + std::to_string(agent_id_));
  spdlog::info("scenario '{}' from {} (run {})", scenario_->def.name, a->source(), run_id_);
  return *scenario_;
}

void AgentSession::choose_run(std::chrono::steady_clock::time_point until) {
  while (std::chrono::steady_clock::now() < until && !stop_requested()) std::this_thread::sleep_for(50ms);
  std::lock_guard<std::mutex> lock(mutex_);
  if (announced_runs_.size() > 1) {
    std::string runs;
    for (const std::string& r : announced_runs_) runs += (runs.empty() ? "" : ", ") + r;
    throw AmbiguousRun(std::to_string(announced_runs_.size()) + " runs are announced on domain " +
                       std::to_string(domain_) + " (" + runs + "): --run-id is required to choose one");
  }
  spdlog::info("joining run {}, the one run announced on domain {} (no --run-id given)", announcement_->run_id(),
               domain_);
}

std::unique_ptr<AgentSession> AgentSession::join(int domain, int agent_id, const NodeOptions& options,
                                                 const std::string& run_id, std::chrono::milliseconds timeout,
                                                 std::chrono::milliseconds rejoin_after) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  for (int attempt = 1;; ++attempt) {
    auto session = std::make_unique<AgentSession>(domain, agent_id, options);
    if (!run_id.empty()) session->accept_only_run(run_id);
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const bool last = left <= rejoin_after;
    // The world announces every second: a participant that has heard nothing by now was either
    // never matched with the world, or matched on its side only (the world never learnt of it).
    try {
      session->wait_for_scenario(last ? std::max(left, std::chrono::milliseconds(0)) : rejoin_after, timeout - left);
      return session;
    } catch (const DdsError&) {
      if (last || stop_requested()) throw;
    }
    spdlog::warn("no scenario within {:.0f} s ({}): joining the domain again with a new participant (attempt {})",
                 rejoin_after.count() / 1e3,
                 session->scenario_reader_->matched().current() == 0 ? "no world discovered"
                                                                     : "a world is matched, but it sent nothing",
                 attempt + 1);
  }
}

void AgentSession::start(Answer answer) {
  answer_ = std::move(answer);
  command_.run_id(run_id_);
  command_.agent(agent_id_);
  command_writer_ = &node_.writer<msg::CommandPubSubType>(command_topic(agent_id_), node_.per_tick(kCommandWriter));
  hello_writer_ = &node_.writer<msg::HelloPubSubType>(kHelloTopic, kNoticeWriter);
  // A new observation writer after the first observation is a new world (one restarted from its
  // checkpoint, with the same run id): it waits for this agent's hello before it ticks on.
  observation_reader_ = &node_.reader<msg::ObservationPubSubType>(
      observation_topic(agent_id_), node_.per_tick(kObservationReader),
      [this](msg::Observation& o, const fdds::SampleInfo&) { on_observation(o); },
      [this](int, int change) {
        if (change > 0 && observed_) rehello_ = true;
      });
}

void AgentSession::on_observation(const msg::Observation& obs) {
  if (obs.run_id() != run_id_ || !hello_said_ || left_) return;
  const std::int64_t received = now_ns();
  if (!observed_.exchange(true)) arm_message_faults();
  command_.tick(obs.tick());
  command_.seq(seq_ + 1);
  command_.observations_received(++observations_received_);
  if (last_observation_seq_ != 0 && obs.seq() > last_observation_seq_ + 1)
    observations_lost_ += obs.seq() - last_observation_seq_ - 1;
  last_observation_seq_ = obs.seq();
  command_.observations_lost(observations_lost_);
  command_.world_sent_ns(obs.world_sent_ns());
  command_.agent_recv_ns(received);
  answer_(obs, command_);
  if (left_) return;  // the law failed on this observation: no answer rather than a made-up one
  command_.agent_sent_ns(now_ns());
  // seq numbers the commands DDS took: a refused one leaves no gap that the world would count as
  // lost on the network; it is a missed deadline there, and counted and logged here.
  if (command_writer_->write(command_))
    ++seq_;
  else
    note_unsent(obs.tick());
}

void AgentSession::note_unsent(std::uint64_t tick) {
  const std::uint64_t n = command_writer_->failures();
  if (n == 1 || n % 100 == 0)
    spdlog::warn("tick {}: DDS refused the command ({}): not sent; {} refused so far", tick,
                 command_writer_->last_failure(), n);
}

int AgentSession::serve() {
  bool world_seen = false;
  auto last_hello = std::chrono::steady_clock::time_point{};
  // Hellos are reliable, so one normally suffices; the repeats (100 ms, doubling up to 1 s) cover
  // a world that was not listening yet, without a hundred agents flooding it meanwhile.
  auto hello_interval = 100ms;
  while (!ended_ && !stop_requested()) {
    if (rehello_.exchange(false)) {
      spdlog::info("a new world joined the run: hello again");
      observed_ = false;
      hello_interval = 100ms;
      last_hello = {};
    }
    const bool matched = command_writer_->matched().current() > 0 &&
                         observation_reader_->matched().current() > 0 && hello_writer_->matched().current() > 0;
    if (matched) world_seen = true;
    if (world_seen && !matched && !ended_) {
      // The end announcement may still be on its way, or a partition may be cutting us off:
      // give the world a few seconds to come back before giving up on it.
      const auto give_up = std::chrono::steady_clock::now() + 5s;
      while (!ended_ && !stop_requested() && std::chrono::steady_clock::now() < give_up &&
             !(command_writer_->matched().current() > 0 && observation_reader_->matched().current() > 0))
        std::this_thread::sleep_for(20ms);
      if (ended_ || stop_requested()) break;
      if (std::chrono::steady_clock::now() >= give_up) {
        spdlog::error("the world vanished without announcing the end");
        return kExitRuntime;
      }
      continue;
    }
    if (!observed_ && matched && std::chrono::steady_clock::now() - last_hello > hello_interval) {
      if (hello_said_) hello_interval = std::min<std::chrono::milliseconds>(2 * hello_interval, 1000ms);
      msg::Hello hello;
      hello.run_id(run_id_);
      hello.agent(agent_id_);
      hello.protocol_version(msg::HERD_PROTOCOL_VERSION);
      hello.agent_sent_ns(now_ns());
      if (hello_writer_->write(hello))
        hello_said_ = true;
      else  // said again at the next interval
        spdlog::warn("DDS refused the hello ({}); saying it again", hello_writer_->last_failure());
      last_hello = std::chrono::steady_clock::now();
    }
    // This thread only says hello and watches for the end: a hundred agents polling at 200 Hz
    // cost a loaded machine more wake-ups than their ticks, and starved discovery. Until the
    // world is matched it wakes on the match itself.
    if (!matched)
      command_writer_->matched().wait_for(1, 50ms);
    else
      std::this_thread::sleep_for(observed_ ? 100ms : 20ms);
  }
  if (const std::uint64_t n = command_writer_->failures())
    spdlog::warn("{} commands were refused by DDS and never sent (not network loss)", n);
  if (ended_ && !left_ && !stop_requested()) wait_for_world_to_close();
  return kExitGoalReached;
}

// The agent stays until the world has every acknowledgment of the end, which it says with its
// second RUN_ENDED: an agent gone before its acknowledgment went out would keep the world
// waiting 3 s for it. It then ends without deleting its participant (end_process), as every
// process of the run does: a deleted participant is removed by every process that hears it
// leave, and in Fast DDS 2.9.1 a removal can race a lease timer and abort (PDP.cpp:1140).
void AgentSession::wait_for_world_to_close() {
  std::optional<ParticipantPrefix> world;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    world = ending_world_;
  }
  if (!world) return;
  const auto since = std::chrono::steady_clock::now();
  const auto waited = [&since] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  // A world that deletes its participant, or whose second announcement was lost, is seen to leave;
  // one already noted as gone before the end (its lease ran out at startup, then it was found
  // again) says nothing: Departures keeps every participant that ever left.
  const bool gone_before = node_.departures().wait_for(*world, 0ms, {});
  bool closed = false, gone = false;
  while (!closed && !gone && !stop_requested() && std::chrono::steady_clock::now() - since < kWorldLeaves) {
    std::unique_lock<std::mutex> lock(mutex_);
    closed = closed_cv_.wait_for(lock, 20ms, [this] { return closed_; });
    lock.unlock();
    gone = !closed && !gone_before && node_.departures().wait_for(*world, 0ms, {});
  }
  if (closed)
    spdlog::info("the world closed the run {:.3f} s after the end announcement: ending", waited());
  else if (gone)
    spdlog::info("the world's participant left {:.2f} s after the end announcement: ending", waited());
  else if (!stop_requested())
    spdlog::warn("the world had not closed the run {:.1f} s after the end announcement: ending anyway", waited());
}

}  // namespace herd::dds
