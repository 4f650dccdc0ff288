// Loss bookkeeping per link from sequence numbers and the agents' own counts, surviving restarts.
#pragma once

#include <cstdint>

namespace herd {

/// One sender's stream as the receiver sees it: gaps in the sequence are losses. Samples arrive
/// in order (DDS drops older ones); a sequence that goes back is a restarted sender.
class SequenceTracker {
 public:
  void received(std::uint64_t seq);
  std::uint64_t received() const { return received_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t sent() const { return received_ + lost_; }

 private:
  std::uint64_t last_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t lost_ = 0;
};

/// Cumulative counts a sender reports about what it received; a count that goes back is a
/// restarted process, whose earlier totals are kept.
class ReportedCounts {
 public:
  void report(std::uint64_t received, std::uint64_t lost);
  std::uint64_t received() const { return banked_received_ + received_; }
  std::uint64_t lost() const { return banked_lost_ + lost_; }

 private:
  std::uint64_t received_ = 0, lost_ = 0;
  std::uint64_t banked_received_ = 0, banked_lost_ = 0;
};

}  // namespace herd
