// One run per domain: the world listens to the scenario topic it announces on, and notices a
// world of another run there (two runs that share a domain would otherwise mix their agents).
#include "run_guard.hpp"

#include "herd/dds/topics.hpp"

#include <thread>

namespace herd::world {

RunGuard::RunGuard(dds::Node& node, std::string run_id) {
  reader_ = &node.reader<msg::ScenarioAnnouncementPubSubType>(
      dds::kScenarioTopic, dds::kDurableReader,
      [seen = seen_, run_id = std::move(run_id)](msg::ScenarioAnnouncement& a, const dds::fdds::SampleInfo& info) {
        if (a.run_id() == run_id) return;
        std::lock_guard<std::mutex> lock(seen->mutex);
        if (seen->rival) return;
        seen->rival = "another run (id " + a.run_id() + ", scenario from " + a.source() +
                      ") is announcing on this domain; exiting instead of serving both";
        seen->participant = info.sample_identity.writer_guid().guidPrefix;
      });
}

std::optional<std::string> RunGuard::rival() const {
  std::lock_guard<std::mutex> lock(seen_->mutex);
  return seen_->rival;
}

bool RunGuard::tell_rival(dds::Writer<msg::ScenarioAnnouncement>& announcer, std::chrono::milliseconds timeout) const {
  using Clock = std::chrono::steady_clock;
  dds::ParticipantPrefix rival;
  {
    std::lock_guard<std::mutex> lock(seen_->mutex);
    if (!seen_->rival) return true;
    rival = seen_->participant;
  }
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (announcer.matched().matched_with(rival)) {
      // Reliable and transient-local: acknowledged means the rival's guard has the announcement.
      const auto left = std::chrono::duration<double>(deadline - Clock::now()).count();
      return announcer.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(std::max(left, 0.0))) ==
             eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    }
    if (!reader_->matched().matched_with(rival)) return true;  // its writer left: the rival is gone
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace herd::world
