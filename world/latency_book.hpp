// What the world measures of time: command round trips, agents' processing time, and in
// realtime how late ticks start and how old the commands in force are.
#pragma once

#include "herd/checkpoint.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace herd::world {

/// p50, p95, p99, max and the sample count of `v`, as summary.json gives every distribution.
nlohmann::json percentiles(const std::vector<double>& v);

class LatencyBook {
 public:
  /// The first ticks include discovery and page faults; like ddsperf, leave them out.
  static constexpr std::uint64_t kWarmupTicks = 20;
  /// Realtime: a tick that starts this share of a period after its slot has overrun.
  static constexpr double kOverrunShare = 0.1;

  explicit LatencyBook(int agents) : applied_(agents) {}

  /// A command answered the observation of `tick`: round trip on the world's clock, the agent's
  /// time on its own.
  void answered(std::uint64_t tick, double rtt_us, double agent_us);
  /// Lockstep: first observation out to last command in, for a tick every agent answered.
  void tick_answered(std::uint64_t tick, double us);
  /// The samples of the worlds before a resume (recounted from latency.csv).
  void restore(LatencySamples samples, std::uint64_t ticks_overrun);

  /// Realtime: how late tick `tick` started on the wall clock.
  void tick_started(std::uint64_t tick, double late_us, double period_us);
  /// Realtime: agent `id` moves from now on with the command answering `tick`, whose
  /// observation the world sent at `sent_ns`.
  void applied(int id, std::uint64_t tick, std::int64_t sent_ns) { applied_.at(id) = {tick, sent_ns}; }
  /// Realtime: how old each up agent's command in force is at tick `tick`, wall time `now_ns`.
  void sample_ages(std::uint64_t tick, std::int64_t now_ns, const std::vector<bool>& up);

  std::uint64_t ticks_overrun() const { return ticks_overrun_; }
  const std::vector<double>& rtt_us() const { return rtt_us_; }
  /// rtt_us, tick_rtt_us, agent_us and warmup_ticks of summary.json.
  nlohmann::json summary() const;
  /// summary.json's "realtime" object.
  nlohmann::json realtime_summary(double dt) const;

 private:
  struct Applied {
    std::uint64_t tick = 0;
    std::int64_t sent_ns = 0;
  };
  std::vector<double> rtt_us_, tick_rtt_us_, agent_us_;
  std::vector<Applied> applied_;
  std::vector<double> tick_lateness_us_, command_age_ms_, command_age_ticks_;
  std::uint64_t ticks_overrun_ = 0;
};

}  // namespace herd::world
