// herd run's own DDS participant: where the world says the run stands (herd/control), and the
// world's simulated clock for a fault plan.
#pragma once

#include "herd/dds/node.hpp"

#include "herdPubSubTypes.h"

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

namespace herd::cli {

/// The world's end as it announced it (RUN_ENDED): summary.json's end_reason and its exit status.
struct AnnouncedEnd {
  std::string reason;
  int exit_code = 0;
  std::int64_t heard_ns = 0;  ///< when herd run heard it first (now_ns); the world announces it twice
};

/// What the worlds of one run announced on herd/control, as herd run heard it. Fed from a DDS
/// thread, read by the watch loop.
class RunAnnouncements {
 public:
  explicit RunAnnouncements(std::string run_id) : run_id_(std::move(run_id)) {}
  /// One RunControl sample; another run's are ignored.
  void heard(const msg::RunControl& c);
  /// Whether a world of this run has started (or, resumed, gone on) ticking; stays true.
  bool ticking() const;
  /// The world's end, once announced.
  std::optional<AnnouncedEnd> ended() const;

 private:
  const std::string run_id_;
  mutable std::mutex mutex_;
  bool ticking_ = false;
  std::optional<AnnouncedEnd> ended_;
};

/// herd run's one participant (the identity `supervisor` under DDS Security): a durable reader of
/// herd/control and, when a fault plan needs it, a reader of the world's clock.
class RunParticipant {
 public:
  /// Throws dds::DdsError.
  RunParticipant(int domain, const dds::NodeOptions& node, const std::string& run_id, bool follow_clock);
  const RunAnnouncements& announced() const { return announced_; }
  /// The world's simulated time from its clock samples; -1 before the first (or without the clock).
  double clock() const { return clock_.load(); }
  dds::Node& node() { return node_; }

 private:
  RunAnnouncements announced_;
  std::atomic<double> clock_{-1.0};
  const std::string run_id_;
  dds::Node node_;  // last: it is closed, and its callbacks stopped, before the members they reach go
};

}  // namespace herd::cli
