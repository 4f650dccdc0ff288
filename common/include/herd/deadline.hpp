// The lockstep deadline: how long the world waits for a command before it counts it missing.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

namespace herd {

/// A bounded multiple of the recent round trips. A lost command can only be told from a slow one
/// by waiting; waiting a fixed second would make a lossy run crawl, waiting too little would
/// count every retransmission as a miss.
class AdaptiveDeadline {
 public:
  struct Params {
    double multiple = 3.0;        ///< deadline = multiple * p95 of the window
    double floor_ms = 2.0;        ///< never less
    double ceiling_ms = 1000.0;   ///< never more; also the value until the window has samples
    std::size_t window = 512;     ///< recent round trips considered
    std::size_t min_samples = 32; ///< below this, the ceiling applies
  };

  AdaptiveDeadline() : AdaptiveDeadline(Params{}) {}
  explicit AdaptiveDeadline(const Params& params) : params_(params) {}
  const Params& params() const { return params_; }

  /// A command's round trip, microseconds (on time or late: a late arrival widens the deadline).
  void add_rtt_us(double rtt_us);
  double deadline_ms() const;

  /// What it learnt so far, for a checkpoint.
  struct State {
    std::vector<double> window;
    std::size_t added = 0;
    double cached_ms = -1.0;
  };
  State state() const { return {std::vector<double>(window_.begin(), window_.end()), added_, cached_ms_}; }
  void restore(const State& s) {
    window_.assign(s.window.begin(), s.window.end());
    added_ = s.added;
    cached_ms_ = s.cached_ms;
  }

 private:
  Params params_;
  std::deque<double> window_;
  std::size_t added_ = 0;
  double cached_ms_ = -1.0;  // recomputed every 16 samples: sorting the window every tick costs
};

}  // namespace herd
