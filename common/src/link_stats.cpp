// Loss bookkeeping per link from sequence numbers and the agents' own counts, surviving restarts.
#include "herd/link_stats.hpp"

namespace herd {

void SequenceTracker::received(std::uint64_t seq) {
  if (last_ != 0 && seq > last_ + 1) lost_ += seq - last_ - 1;
  last_ = seq;
  ++received_;
}

void ReportedCounts::report(std::uint64_t received, std::uint64_t lost) {
  if (received < received_) {
    banked_received_ += received_;
    banked_lost_ += lost_;
  }
  received_ = received;
  lost_ = lost;
}

}  // namespace herd
