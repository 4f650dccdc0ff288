// The lockstep deadline: how long the world waits for a command before it counts it missing.
#include "herd/deadline.hpp"

#include "herd/metrics.hpp"

#include <algorithm>
#include <vector>

namespace herd {

void AdaptiveDeadline::add_rtt_us(double rtt_us) {
  window_.push_back(rtt_us);
  if (window_.size() > params_.window) window_.pop_front();
  if (window_.size() < params_.min_samples || ++added_ % 16 != 0) return;
  // p95, not p99: one slow outlier in a window must not stretch the wait of every lossy tick.
  const double p95_ms = percentile(std::vector<double>(window_.begin(), window_.end()), 95) / 1000.0;
  cached_ms_ = std::clamp(params_.multiple * p95_ms, params_.floor_ms, params_.ceiling_ms);
}

double AdaptiveDeadline::deadline_ms() const {
  return cached_ms_ < 0.0 ? params_.ceiling_ms : cached_ms_;
}

}  // namespace herd
