// Node, Writer and Reader (common/dds node.hpp) over real Fast DDS in one process: callbacks in
// place before a reader exists, no participant left behind by a failed constructor, refused
// writes counted apart from sent ones, the unicast star, the shared-memory writer profiles,
// departures, a close Fast DDS refuses. Domains 170-172, 178, 183, 55, 76.
#include "herd/dds/node.hpp"
#include "herd/dds/discovery_server.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/topics.hpp"
#include "herd/dds/writer_profiles.hpp"

#include "herdPubSubTypes.h"

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <atomic>
#include <cstdlib>
#include <thread>
#include <type_traits>

namespace herd::dds {
namespace {

using namespace std::chrono_literals;

class NodeTest : public ::testing::Test {
 protected:
  void SetUp() override { setenv("HERD_PROFILES", HERD_PROFILES_FILE, 0); }
};

bool eventually(const std::function<bool()>& done, std::chrono::milliseconds within = 3s) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (!done() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  return done();
}

// A participant that closes is noted as gone by the others: agents close theirs only once the
// world's has gone (AgentSession::serve). Domain 76.
TEST_F(NodeTest, AParticipantThatClosesIsNotedAsGone) {
  Node stays(76, "herd-test-stays");
  auto& reader =
      stays.reader<msg::ClockPubSubType>(kClockTopic, kClockReader, [](msg::Clock&, const fdds::SampleInfo&) {});
  auto leaves = std::make_unique<Node>(76, "herd-test-leaves");
  leaves->writer<msg::ClockPubSubType>(kClockTopic, kClockWriter);
  ASSERT_TRUE(reader.matched().wait_for(1, 5s)) << "the two participants never matched";
  const ParticipantPrefix prefix = leaves->participant()->guid().guidPrefix;
  EXPECT_FALSE(stays.departures().wait_for(prefix, 300ms, {})) << "noted as gone while still there";
  const auto asked = std::chrono::steady_clock::now();
  EXPECT_FALSE(stays.departures().wait_for(prefix, 5s, [] { return true; }));
  EXPECT_LT(std::chrono::steady_clock::now() - asked, 1s) << "a wait told to give up went on";
  leaves->close();
  EXPECT_TRUE(stays.departures().wait_for(prefix, 5s, {})) << "its leaving went unnoted";
  EXPECT_GE(stays.departures().count(), 1u);
}

// A writer of the same participant is matched while the reader is being made: a callback
// assigned after creation would miss that match (and race the DDS thread that calls it).
TEST_F(NodeTest, AMatchCallbackGivenToReaderSeesTheMatchMadeAsTheReaderIsCreated) {
  Node node(170, "herd-test-match");
  node.writer<msg::ClockPubSubType>(kClockTopic, kClockWriter);
  std::atomic<int> matches{0};
  node.reader<msg::ClockPubSubType>(
      kClockTopic, kClockReader, [](msg::Clock&, const fdds::SampleInfo&) {},
      [&](int, int change) {
        if (change > 0) ++matches;
      });
  EXPECT_TRUE(eventually([&] { return matches.load() >= 1; })) << "the reader's first match went unseen";
}

template <class R, class = void>
struct AssignableOnMatched : std::false_type {};
template <class R>
struct AssignableOnMatched<R, std::void_t<decltype(std::declval<R&>().on_matched = {})>> : std::true_type {};

// A match callback assigned after the reader exists races the DDS thread that calls it: the
// only way in is Node::reader's argument.
TEST_F(NodeTest, AReaderTakesItsMatchCallbackOnlyAsItIsMade) {
  EXPECT_FALSE(AssignableOnMatched<Reader<msg::Clock>>::value) << "Reader::on_matched can be assigned after creation";
}

// A reader with a sample on loan cannot be deleted: close() says so, in its result and in the
// log, keeps the participant, and deletes it once the loan is back. Domain 178.
TEST_F(NodeTest, ACloseThatDdsRefusesIsReportedAndTriedAgain) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(32);
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));
  Node node(178, "herd-test-close");
  auto& writer = node.writer<msg::ClockPubSubType>(kClockTopic, kClockWriter);
  fdds::DataReader* raw = node.participant()
                              ->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)
                              ->create_datareader(writer.raw()->get_topic(), fdds::DATAREADER_QOS_DEFAULT);
  ASSERT_NE(raw, nullptr);
  ASSERT_TRUE(writer.matched().wait_for(1, 3s));
  ASSERT_TRUE(writer.write(msg::Clock()));
  ASSERT_TRUE(raw->wait_for_unread_message(eprosima::fastrtps::Duration_t(3, 0)));
  fdds::LoanableSequence<msg::Clock> data;
  fdds::SampleInfoSeq infos;
  ASSERT_EQ(raw->take(data, infos), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(node.close()) << "a refused delete was reported as a close";
  EXPECT_NE(fdds::DomainParticipantFactory::get_instance()->lookup_participant(178), nullptr);
  bool logged = false;
  for (const std::string& line : sink->last_formatted()) logged = logged || line.find("failed") != std::string::npos;
  spdlog::set_default_logger(previous);
  EXPECT_TRUE(logged) << "the refused delete went unlogged";
  ASSERT_EQ(raw->return_loan(data, infos), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_TRUE(node.close());
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->lookup_participant(178), nullptr)
      << "the participant stayed after the loan was back and close() was called again";
}

// The star: a participant told the hub's address finds the hub's participant by unicast; one
// that announces itself by multicast finds nothing, since the hub opens no multicast socket.
TEST_F(NodeTest, UnderTheStarTheHubIsFoundThroughItsAddressAndNotByMulticast) {
  NodeOptions hub_options;
  hub_options.hub = "127.0.0.1:" + std::to_string(free_udp_port("127.0.0.1"));
  hub_options.is_hub = true;
  Node hub(183, "herd-test-hub", hub_options);
  auto& hub_writer = hub.writer<msg::ClockPubSubType>(kClockTopic, kClockWriter);
  NodeOptions spoke_options;
  spoke_options.hub = hub_options.hub;
  Node spoke(183, "herd-test-spoke", spoke_options);
  auto& spoke_reader =
      spoke.reader<msg::ClockPubSubType>(kClockTopic, kClockReader, [](msg::Clock&, const fdds::SampleInfo&) {});
  EXPECT_TRUE(spoke_reader.matched().wait_for(1, 5s)) << "the spoke never matched the hub";
  Node multicast(183, "herd-test-multicast");
  auto& multicast_reader =
      multicast.reader<msg::ClockPubSubType>(kClockTopic, kClockReader, [](msg::Clock&, const fdds::SampleInfo&) {});
  std::this_thread::sleep_for(2s);  // several announcement periods
  EXPECT_EQ(multicast_reader.matched().current(), 0) << "a multicast participant found the hub";
  EXPECT_EQ(hub_writer.matched().current(), 1) << "the hub's writer should see the spoke alone";
}

TEST_F(NodeTest, AHubThatIsNotAddressAndPortIsRefused) {
  for (const char* bad : {"127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:70000", ":7410",
                          "no-such-host.invalid:7410", "10.0.0.300:7410"}) {
    NodeOptions options;
    options.hub = bad;
    EXPECT_THROW(Node(183, "herd-test-bad-hub", options), DdsError) << bad;
  }
  EXPECT_EQ(udp_locator("10.0.0.5:7900", "hub").port, 7900u);
}

// A compose service or a k8s Service is a name: resolved at start to the address it stands for.
TEST_F(NodeTest, AHubNamedByHostIsResolvedToItsAddress) {
  using eprosima::fastrtps::rtps::IPLocator;
  const auto l = udp_locator("localhost:7900", "hub");
  EXPECT_EQ(IPLocator::ip_to_string(l), "127.0.0.1");
  EXPECT_EQ(l.port, 7900u);
}

// The QoS set is checked after the participant exists: the failure must delete it.
TEST_F(NodeTest, AConstructorThatThrowsLeavesNoParticipantBehind) {
  NodeOptions options;
  options.qos = "no_such_qos_set";
  EXPECT_THROW(Node(171, "herd-test-throw", options), DdsError);
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->lookup_participant(171), nullptr)
      << "the participant of a Node whose constructor threw is still on the domain";
}

// Writer profile whose history holds one sample and waits for nothing when full.
const char* kBlockingProfiles = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="test_full_writer">
    <topic><historyQos><kind>KEEP_ALL</kind></historyQos>
      <resourceLimitsQos><max_samples>1</max_samples><max_instances>1</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
    <qos><reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
      <durability><kind>VOLATILE</kind></durability></qos>
  </data_writer>
</profiles></dds>)";

// A reliable reader that keeps one sample and is never read holds back its acknowledgement of
// the next: the writer's one-sample history stays full and DDS refuses the write.
TEST_F(NodeTest, AWriteDdsRefusesIsReportedAndCounted) {
  load_profiles();
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_string(kBlockingProfiles,
                                                                                      std::strlen(kBlockingProfiles)),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  Node node(172, "herd-test-refused");
  auto& writer = node.writer<msg::ClockPubSubType>(kClockTopic, "test_full_writer");
  fdds::Subscriber* sub = node.participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  rq.resource_limits().max_samples = 1;
  rq.resource_limits().max_instances = 1;
  rq.resource_limits().max_samples_per_instance = 1;
  ASSERT_NE(sub->create_datareader(writer.raw()->get_topic(), rq), nullptr);
  ASSERT_TRUE(writer.matched().wait_for(1, 3s));
  EXPECT_EQ(writer.failures(), 0u);
  EXPECT_EQ(writer.last_failure(), "");
  msg::Clock c;
  int refused = 0;
  for (int i = 0; i < 5; ++i) {
    c.tick(i);
    if (!writer.write(c)) ++refused;
  }
  EXPECT_GE(refused, 1) << "no write was refused: the test's premise does not hold";
  EXPECT_EQ(writer.failures(), static_cast<std::uint64_t>(refused));
  EXPECT_NE(writer.last_failure().find("timeout"), std::string::npos) << writer.last_failure();
}

// On shared memory the reliable set's per-tick writers are its shared-memory profiles, which
// differ from the plain ones only in the NACK-suppression timer: the same reliability,
// durability, history and heartbeat, so that a run on shared memory keeps the set's meaning.
TEST_F(NodeTest, OnSharedMemoryTheReliableWritersDifferOnlyInTheirNackSuppression) {
  EXPECT_EQ(writer_profile_on(kTransportShm, "reliable." + kCommandWriter), "reliable.shm." + kCommandWriter);
  EXPECT_EQ(writer_profile_on(kTransportUdp, "reliable." + kCommandWriter), "reliable." + kCommandWriter);
  EXPECT_EQ(writer_profile_on(kTransportShm, "reliable_large." + kCommandWriter), "reliable_large." + kCommandWriter);
  EXPECT_EQ(writer_profile_on(kTransportShm, kDurableWriter), kDurableWriter);
  auto suppression_of = [](const std::string& transport) {
    NodeOptions options;
    options.transport = transport;
    Node node(55, "herd-test-writer-profiles", options);
    const auto& times = node.writer<msg::ObservationPubSubType>(observation_topic(1), node.per_tick(kObservationWriter))
                            .raw()
                            ->get_qos()
                            .reliable_writer_qos()
                            .times;
    return times.nackSupressionDuration;
  };
  EXPECT_GT(suppression_of(kTransportShm), suppression_of(kTransportUdp)) << "the writer did not take its shm profile";
  namespace xp = eprosima::fastrtps::xmlparser;
  for (const std::string& kind : {kObservationWriter, kCommandWriter}) {
    eprosima::fastrtps::PublisherAttributes plain, tuned;
    ASSERT_EQ(xp::XMLProfileManager::fillPublisherAttributes("reliable." + kind, plain, false), xp::XMLP_ret::XML_OK);
    ASSERT_EQ(xp::XMLProfileManager::fillPublisherAttributes("reliable.shm." + kind, tuned, false),
              xp::XMLP_ret::XML_OK);
    EXPECT_EQ(tuned.qos.m_reliability.kind, plain.qos.m_reliability.kind) << kind;
    EXPECT_EQ(tuned.qos.m_durability.kind, plain.qos.m_durability.kind) << kind;
    EXPECT_EQ(tuned.qos.m_disablePositiveACKs.enabled, plain.qos.m_disablePositiveACKs.enabled) << kind;
    EXPECT_EQ(tuned.topic.historyQos.kind, plain.topic.historyQos.kind) << kind;
    EXPECT_EQ(tuned.topic.historyQos.depth, plain.topic.historyQos.depth) << kind;
    EXPECT_EQ(tuned.times.heartbeatPeriod, plain.times.heartbeatPeriod) << kind;
    EXPECT_EQ(tuned.times.nackResponseDelay, plain.times.nackResponseDelay) << kind;
    EXPECT_EQ(tuned.qos.disable_heartbeat_piggyback, plain.qos.disable_heartbeat_piggyback) << kind;
  }
}

}  // namespace
}  // namespace herd::dds
