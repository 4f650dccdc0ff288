// herd run's own DDS participant: where the world says the run stands (herd/control), and the
// world's simulated clock for a fault plan.
#include "run_participant.hpp"

#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

namespace herd::cli {

void RunAnnouncements::heard(const msg::RunControl& c) {
  if (c.run_id() != run_id_) return;  // a durable sample of another run on this domain
  std::lock_guard<std::mutex> lock(mutex_);
  if (c.state() == msg::RUN_TICKING) ticking_ = true;
  if (c.state() == msg::RUN_ENDED && !ended_) ended_ = AnnouncedEnd{c.reason(), c.exit_code(), now_ns()};
}

bool RunAnnouncements::ticking() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ticking_;
}

std::optional<AnnouncedEnd> RunAnnouncements::ended() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ended_;
}

RunParticipant::RunParticipant(int domain, const dds::NodeOptions& node, const std::string& run_id,
                               bool follow_clock)
    : announced_(run_id), run_id_(run_id), node_(domain, "herd-supervisor", node) {
  node_.reader<msg::RunControlPubSubType>(dds::kControlTopic, dds::kDurableReader,
                                          [this](msg::RunControl& c, const dds::fdds::SampleInfo&) { announced_.heard(c); });
  if (!follow_clock) return;
  node_.reader<msg::ClockPubSubType>(dds::kClockTopic, dds::kClockReader, [this](msg::Clock& c, const dds::fdds::SampleInfo&) {
    if (c.run_id() == run_id_) clock_ = c.t();
  });
}

}  // namespace herd::cli
