// `herd run --statistics` switches on Fast DDS's statistics module in every process: a DDS tap
// sees the statistics DataWriters appear in discovery, and sees none without the flag.
#include "harness.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <gtest/gtest.h>

#include <mutex>
#include <set>

namespace herd::test {
namespace {

namespace fdds = eprosima::fastdds::dds;

class TopicTap : public fdds::DomainParticipantListener {
 public:
  explicit TopicTap(int domain) {
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        domain, fdds::PARTICIPANT_QOS_DEFAULT, this, fdds::StatusMask::none());
  }
  ~TopicTap() override { fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_); }

  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    topics_.insert(info.info.topicName().to_string());
  }
  std::set<std::string> topics() {
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> topics_;
};

std::set<std::string> topics_seen_during_run(int domain, bool statistics) {
  TopicTap tap(domain);
  const std::string dir = fresh_dir(statistics ? "statistics_on" : "statistics_off");
  std::vector<std::string> argv{bin("herd"), "run", "--transport", "udp", source("scenarios/corridor.yaml"), "--out", dir, "--domain",
                                std::to_string(domain), "--no-plot"};
  if (statistics) argv.push_back("--statistics");
  const Result r = run(argv);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return tap.topics();
}

TEST(Statistics, FlagPublishesFastDdsStatisticsTopics) {
  const auto on = topics_seen_during_run(59, true);
  EXPECT_TRUE(on.count("herd/obs/sheep_1"));  // the tap heard the run at all
  EXPECT_TRUE(on.count("_fastdds_statistics_resent_datas"));
  EXPECT_TRUE(on.count("_fastdds_statistics_network_latency"));
  const auto off = topics_seen_during_run(59, false);
  EXPECT_TRUE(off.count("herd/obs/sheep_1"));
  EXPECT_FALSE(off.count("_fastdds_statistics_resent_datas"));
}

}  // namespace
}  // namespace herd::test
