// herd-pingpong: the bare Fast DDS round trip between two processes, through the project's own
// glue (herd::dds::Node), QoS profiles (config/herd_profiles.xml) and IDL type (herd::msg::Command).
// It is the floor the world's per-tick round trip is compared against in scripts/bench.sh.
//
//   herd-pingpong --role pong --domain 150 &
//   herd-pingpong --role ping --domain 150 --samples 5000 --warmup 200   # JSON on stdout
//
// ping writes a Command on "bench/ping" with the observation_writer profile (the world -> agent
// direction); pong answers from its listener, on the DDS receive thread, with the command_writer
// profile on "bench/pong" (agent -> world), exactly as AgentSession answers an observation. The
// round trip is stamped in ping's listener when the echo is taken, against the echoed
// world_sent_ns, as WorldApp/Inbox stamp the world's round trips; the time the ping main thread
// then needs to wake up on the condition variable is reported separately (wake_*).
#include "herd/dds/log.hpp"
#include "herd/dds/node.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/metrics.hpp"

#include "herdPubSubTypes.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <iostream>
#include <mutex>
#include <numeric>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
using herd::now_ns;
namespace hdds = herd::dds;

const std::string kPingTopic = "bench/ping";
const std::string kPongTopic = "bench/pong";
/// Command.tick of "done, pong may leave".
constexpr std::uint64_t kDoneTick = ~0ULL - 1;

struct Options {
  std::string role;
  int samples = 5000;
  int warmup = 200;
  double match_timeout_s = 30.0;  // ping: discovery both ways; pong: the first ping
  double timeout_s = 30.0;        // pong: idle time before it gives up; ping: per echo
};

nlohmann::json stats_us(std::vector<double> v) {
  nlohmann::json j;
  j["samples"] = v.size();
  if (v.empty()) return j;
  const double sum = std::accumulate(v.begin(), v.end(), 0.0);
  j["p50_us"] = herd::percentile(v, 50);
  j["p90_us"] = herd::percentile(v, 90);
  j["p95_us"] = herd::percentile(v, 95);
  j["p99_us"] = herd::percentile(v, 99);
  j["max_us"] = herd::percentile(v, 100);
  j["min_us"] = herd::percentile(v, 0);
  j["mean_us"] = sum / v.size();
  return j;
}

// ---------------------------------------------------------------------------------------------
int run_pong(int domain, const Options& o) {
  hdds::Node node(domain, "herd-pingpong-pong");
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::uint64_t echoed = 0;
  std::int64_t last_rx_ns = 0;

  auto& writer = node.writer<herd::msg::CommandPubSubType>(kPongTopic, node.per_tick(hdds::kCommandWriter));
  herd::msg::Command echo;
  node.reader<herd::msg::CommandPubSubType>(
      kPingTopic, node.per_tick(hdds::kObservationReader),
      [&](herd::msg::Command& in, const hdds::fdds::SampleInfo&) {
        const std::int64_t received = now_ns();
        if (in.tick() == kDoneTick) {
          std::lock_guard<std::mutex> lock(mutex);
          done = true;
          cv.notify_all();
          return;
        }
        // Answer on the DDS thread, as AgentSession::on_observation does.
        echo.tick(in.tick());
        echo.seq(in.seq());
        echo.world_sent_ns(in.world_sent_ns());
        echo.agent_recv_ns(received);
        echo.agent_sent_ns(now_ns());
        if (!writer.write(echo)) spdlog::warn("DDS refused an echo ({})", writer.last_failure());
        std::lock_guard<std::mutex> lock(mutex);
        ++echoed;
        last_rx_ns = received;
      });

  spdlog::info("pong on domain {}: echoing {} -> {}", domain, kPingTopic, kPongTopic);
  const std::int64_t started = now_ns();
  bool was_matched = false;
  int code = herd::kExitGoalReached;
  std::unique_lock<std::mutex> lock(mutex);
  while (!done) {
    cv.wait_for(lock, 100ms, [&] { return done; });
    if (done) break;
    if (herd::stop_requested()) {
      spdlog::warn("stopped by a signal");
      code = herd::kExitRuntime;
      break;
    }
    const bool matched = writer.matched().current() > 0;
    if (matched) was_matched = true;
    if (was_matched && !matched) {  // ping left without saying done
      spdlog::warn("ping vanished after {} echoes", echoed);
      code = herd::kExitRuntime;
      break;
    }
    const std::int64_t now = now_ns();
    const double idle_s = (now - (last_rx_ns ? last_rx_ns : started)) / 1e9;
    if (idle_s > (last_rx_ns ? o.timeout_s : o.match_timeout_s)) {
      spdlog::error("no ping for {:.0f} s after {} echoes; giving up", idle_s, echoed);
      code = herd::kExitRuntime;
      break;
    }
  }
  spdlog::info("pong done: {} echoes", echoed);
  lock.unlock();
  // Let the last echoes be acknowledged before the participant goes.
  writer.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  return code;
}

// ---------------------------------------------------------------------------------------------
using CommandWriter = hdds::Writer<herd::msg::Command>;

/// The echo ping's main thread waits for, filled in by the reader's listener.
struct EchoSlot {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t awaited = 0;  // tick of the echo the main thread waits for
  bool arrived = false;
  std::int64_t rtt_ns = 0, turnaround_ns = 0, arrived_ns = 0;
};

/// The measured pings' times, in microseconds, and the resends.
struct PingSamples {
  std::vector<double> rtt_us, wake_us, turnaround_us, write_us;
  std::uint64_t resends = 0, lost_measured = 0;
};

/// Ping k, resent until its echo comes back; false (after logging why) when none comes in time.
bool ping_once(CommandWriter& writer, EchoSlot& slot, herd::msg::Command& ping, int k, const Options& o,
               PingSamples& s) {
  const auto echo_timeout = std::chrono::milliseconds(long(std::min(o.timeout_s, 1.0) * 1000));
  {
    std::lock_guard<std::mutex> lock(slot.mutex);
    slot.awaited = static_cast<std::uint64_t>(k);
    slot.arrived = false;
  }
  ping.tick(k);
  ping.seq(k);
  // The first pings may precede the moment pong's writer matched us (the two directions are
  // discovered separately, and the topics are volatile): resend until the echo comes back.
  bool ok = false;
  for (int attempt = 0; !ok && !herd::stop_requested(); ++attempt) {
    const std::int64_t sent = now_ns();
    ping.world_sent_ns(sent);
    if (!writer.write(ping)) spdlog::warn("DDS refused a ping ({})", writer.last_failure());
    const std::int64_t written = now_ns();
    std::unique_lock<std::mutex> lock(slot.mutex);
    ok = slot.cv.wait_for(lock, echo_timeout, [&] { return slot.arrived; });
    if (ok) {
      const std::int64_t woke = now_ns();
      if (k >= o.warmup && attempt == 0) {
        s.rtt_us.push_back(slot.rtt_ns / 1e3);
        s.wake_us.push_back((woke - slot.arrived_ns) / 1e3);
        s.turnaround_us.push_back(slot.turnaround_ns / 1e3);
        s.write_us.push_back((written - sent) / 1e3);
      } else if (k >= o.warmup) {
        ++s.lost_measured;  // a measured ping that needed a resend: its round trip is not kept
      }
    } else {
      ++s.resends;
      if ((attempt + 1) * echo_timeout.count() > o.timeout_s * 1000) {
        spdlog::error("no echo of ping {} within {:.0f} s", k, o.timeout_s);
        return false;
      }
    }
  }
  return true;
}

/// Tell pong to leave; a few times, and wait for the acknowledgement (reliable writer).
void say_goodbye(CommandWriter& writer) {
  herd::msg::Command bye;
  bye.tick(kDoneTick);
  for (int i = 0; i < 3; ++i)
    if (!writer.write(bye)) spdlog::warn("DDS refused the goodbye ({})", writer.last_failure());
  writer.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
}

nlohmann::json ping_report(const PingSamples& s, double wall_s, int domain, const Options& o) {
  nlohmann::json out = stats_us(s.rtt_us);
  out["warmup"] = o.warmup;
  out["resends"] = s.resends;
  out["measured_pings_resent"] = s.lost_measured;
  out["wall_time_s"] = wall_s;
  out["domain"] = domain;
  out["topic"] = kPingTopic + " -> " + kPongTopic;
  out["profiles"] = "reliable." + hdds::kObservationWriter + " / reliable." + hdds::kCommandWriter;
  out["type"] = "herd::msg::Command";
  out["note"] = "rtt stamped in ping's DDS listener (as the world stamps commands); "
                "wake = listener notify -> ping main thread running; "
                "pong_turnaround = pong take -> echo write (pong clock); "
                "write = DataWriter::write() call on ping";
  out["wake"] = stats_us(s.wake_us);
  out["pong_turnaround"] = stats_us(s.turnaround_us);
  out["write"] = stats_us(s.write_us);
  return out;
}

int run_ping(int domain, const Options& o) {
  hdds::Node node(domain, "herd-pingpong-ping");
  EchoSlot slot;
  auto& writer = node.writer<herd::msg::CommandPubSubType>(kPingTopic, node.per_tick(hdds::kObservationWriter));
  auto& reader = node.reader<herd::msg::CommandPubSubType>(
      kPongTopic, node.per_tick(hdds::kCommandReader), [&](herd::msg::Command& in, const hdds::fdds::SampleInfo&) {
        const std::int64_t received = now_ns();
        std::lock_guard<std::mutex> lock(slot.mutex);
        if (in.tick() != slot.awaited || slot.arrived) return;  // a stale echo of a resent ping
        slot.arrived = true;
        slot.arrived_ns = received;
        slot.rtt_ns = received - in.world_sent_ns();
        slot.turnaround_ns = in.agent_sent_ns() - in.agent_recv_ns();
        slot.cv.notify_one();
      });

  const auto match_timeout = std::chrono::milliseconds(long(o.match_timeout_s * 1000));
  if (!writer.matched().wait_for(1, match_timeout) || !reader.matched().wait_for(1, match_timeout)) {
    spdlog::error("pong not matched within {:.0f} s on domain {} (is herd-pingpong --role pong running?)",
                  o.match_timeout_s, domain);
    return herd::kExitRuntime;
  }
  spdlog::info("matched both ways on domain {}; {} warm-up + {} samples", domain, o.warmup, o.samples);

  PingSamples samples;
  samples.rtt_us.reserve(o.samples);
  samples.write_us.reserve(o.samples);
  samples.wake_us.reserve(o.samples);
  samples.turnaround_us.reserve(o.samples);
  herd::msg::Command ping;
  ping.run_id("bench");
  const std::int64_t t_start = now_ns();
  const int total = o.warmup + o.samples;
  for (int k = 0; k < total && !herd::stop_requested(); ++k)
    if (!ping_once(writer, slot, ping, k, o, samples)) return herd::kExitRuntime;
  const double wall_s = (now_ns() - t_start) / 1e9;

  say_goodbye(writer);
  std::cout << ping_report(samples, wall_s, domain, o).dump() << std::endl;
  if (herd::stop_requested()) return herd::kExitRuntime;
  return samples.rtt_us.empty() ? herd::kExitRuntime : herd::kExitGoalReached;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"herd-pingpong: bare Fast DDS round trip through the herd DDS glue and QoS profiles"};
  herd::CommonOptions common;
  Options o;
  app.add_option("--role", o.role, "ping (measures, prints JSON) or pong (echoes)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--samples", o.samples, "measured round trips (ping)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--warmup", o.warmup, "round trips left out before measuring (ping)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--match-timeout", o.match_timeout_s, "seconds to wait for the other side")
      ->capture_default_str();
  app.add_option("--timeout", o.timeout_s,
                 "ping: seconds without an echo before failing; pong: idle seconds before leaving")
      ->capture_default_str();
  herd::add_common_options(app, common);
  CLI11_PARSE(app, argc, argv);

  try {
    herd::setup_logging("pingpong-" + o.role, common.log_level);
    herd::install_stop_signals();
    const int domain = herd::resolve_domain(common);
    return o.role == "ping" ? run_ping(domain, o) : run_pong(domain, o);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return herd::kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return herd::kExitRuntime;
  }
}
