// The lockstep deadline: how long the world waits for a command before it counts it missing.
#include "herd/deadline.hpp"

#include <algorithm>
#include <vector>

namespace herd {

void AdaptiveDeadline::add_rtt_us(double rtt_us) {
  if (params_.floor_ms >= params_.ceiling_ms) return;  // fixed: nothing to learn, nothing to pay
  window_.push_back(rtt_us);
  if (window_.size() > params_.window) window_.pop_front();
  if (window_.size() < params_.min_samples || ++added_ % 16 != 0) return;
  // p95, not p99: one slow outlier in a window must not stretch the wait of every lossy tick.
  // This runs on the world's tick path: a selection, not a sort.
  std::vector<double> v(window_.begin(), window_.end());
  const auto k = static_cast<std::ptrdiff_t>(0.95 * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  cached_ms_ = std::clamp(params_.multiple * v[k] / 1000.0, params_.floor_ms, params_.ceiling_ms);
}

double AdaptiveDeadline::deadline_ms() const {
  return cached_ms_ < 0.0 ? params_.ceiling_ms : cached_ms_;
}

}  // namespace herd
