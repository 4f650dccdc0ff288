// What the world measures of time (latency_book.hpp).
#include "latency_book.hpp"

#include "herd/metrics.hpp"

#include <string>

namespace herd::world {

nlohmann::json percentiles(const std::vector<double>& v) {
  return {{"p50", percentile(v, 50)}, {"p95", percentile(v, 95)}, {"p99", percentile(v, 99)},
          {"max", percentile(v, 100)}, {"samples", v.size()}};
}

void LatencyBook::answered(std::uint64_t tick, double rtt_us, double agent_us) {
  if (tick < kWarmupTicks) return;
  rtt_us_.push_back(rtt_us);
  agent_us_.push_back(agent_us);
}

void LatencyBook::tick_answered(std::uint64_t tick, double us) {
  if (tick >= kWarmupTicks) tick_rtt_us_.push_back(us);
}

void LatencyBook::restore(LatencySamples samples, std::uint64_t ticks_overrun) {
  rtt_us_ = std::move(samples.rtt_us);
  agent_us_ = std::move(samples.agent_us);
  tick_rtt_us_ = std::move(samples.tick_rtt_us);
  ticks_overrun_ = ticks_overrun;
}

void LatencyBook::tick_started(std::uint64_t tick, double late_us, double period_us) {
  if (tick < kWarmupTicks) return;
  tick_lateness_us_.push_back(late_us);
  if (late_us > kOverrunShare * period_us) ++ticks_overrun_;
}

void LatencyBook::sample_ages(std::uint64_t tick, std::int64_t now_ns, const std::vector<bool>& up) {
  if (tick < kWarmupTicks) return;
  for (std::size_t id = 0; id < applied_.size(); ++id)
    if (up[id] && applied_[id].sent_ns > 0) {
      command_age_ms_.push_back((now_ns - applied_[id].sent_ns) / 1e6);
      command_age_ticks_.push_back(double(tick - applied_[id].tick));
    }
}

nlohmann::json LatencyBook::summary() const {
  return {{"rtt_us", percentiles(rtt_us_)},
          {"tick_rtt_us", percentiles(tick_rtt_us_)},
          {"agent_us", percentiles(agent_us_)},
          {"warmup_ticks", kWarmupTicks}};
}

nlohmann::json LatencyBook::realtime_summary(double dt) const {
  const double overrun_ratio = tick_lateness_us_.empty() ? 0.0 : double(ticks_overrun_) / tick_lateness_us_.size();
  return {{"period_ms", dt * 1e3},
          {"ticks_overrun", ticks_overrun_},
          {"overrun_ratio", overrun_ratio},
          {"overrun_means", "the tick started more than " + std::to_string(int(kOverrunShare * 100)) +
                                " % of a period after its slot on the wall clock"},
          {"tick_lateness_us", percentiles(tick_lateness_us_)},
          {"command_age_ms", percentiles(command_age_ms_)},
          {"command_age_ticks", percentiles(command_age_ticks_)}};
}

}  // namespace herd::world
