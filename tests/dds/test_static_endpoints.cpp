// The static endpoint file (common/dds static_endpoints.hpp): it declares every endpoint that a
// run's processes open, with their profiles' QoS, and participants match through it alone.
// Domain 173.
#include "herd/dds/grants.hpp"
#include "herd/dds/node.hpp"
#include "herd/dds/static_endpoints.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

namespace herd::dds {
namespace {

using namespace std::chrono_literals;

struct Declared {
  int user_id;
  std::string type, reliability, durability, kind;
};

/// (topic, writer?) -> what the file declares; fails the test on a repeated entry or user id.
std::map<std::pair<std::string, bool>, Declared> parse(const std::string& xml) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::pair<std::string, bool>, Declared> out;
  std::set<int> ids;
  const auto* root = doc.FirstChildElement("staticdiscovery");
  EXPECT_NE(root, nullptr);
  if (!root) return out;
  for (const auto* p = root->FirstChildElement("participant"); p; p = p->NextSiblingElement("participant"))
    for (const auto* e = p->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag != "writer" && tag != "reader") continue;
      auto text = [&](const char* child) {
        const auto* c = e->FirstChildElement(child);
        return std::string(c && c->GetText() ? c->GetText() : "");
      };
      const Declared d{std::atoi(text("userId").c_str()), text("topicDataType"), text("reliabilityQos"),
                       text("durabilityQos"), text("topicKind")};
      EXPECT_TRUE(ids.insert(d.user_id).second) << "user id " << d.user_id << " twice";
      EXPECT_GT(d.user_id, 0);
      EXPECT_LE(d.user_id, kMaxUserId);
      EXPECT_TRUE(out.emplace(std::pair{text("topicName"), tag == "writer"}, d).second)
          << tag << " of " << text("topicName") << " twice";
    }
  return out;
}

class StaticEndpoints : public ::testing::Test {
 protected:
  void SetUp() override { setenv("HERD_PROFILES", HERD_PROFILES_FILE, 0); }
};

// The IDL's own type names, not the table's spelling of them.
std::map<std::string, std::string> idl_types(int sheep) {
  std::map<std::string, std::string> t{
      {kScenarioTopic, msg::ScenarioAnnouncementPubSubType().getName()},
      {kControlTopic, msg::RunControlPubSubType().getName()},
      {kSheepdogStatusTopic, msg::SheepdogStatusPubSubType().getName()},
      {kClockTopic, msg::ClockPubSubType().getName()},
      {kFaultNoticeTopic, msg::FaultNoticePubSubType().getName()},
      {kHelloTopic, msg::HelloPubSubType().getName()},
      {kStateTopic, msg::WorldStatePubSubType().getName()}};
  for (int id = 0; id <= sheep; ++id) {
    t[observation_topic(id)] = msg::ObservationPubSubType().getName();
    t[command_topic(id)] = msg::CommandPubSubType().getName();
  }
  return t;
}

TEST_F(StaticEndpoints, EveryTopicOfTheRunHasOneWriterAndOneReaderOfItsIdlType) {
  const auto declared = parse(static_endpoints_xml(5, kDefaultQos));
  const auto types = idl_types(5);
  EXPECT_EQ(declared.size(), 2 * all_topics(5).size());
  for (const std::string& topic : all_topics(5))
    for (bool writer : {true, false}) {
      const auto it = declared.find({topic, writer});
      ASSERT_NE(it, declared.end()) << (writer ? "no writer of " : "no reader of ") << topic;
      EXPECT_EQ(it->second.type, types.at(topic)) << topic;
      EXPECT_EQ(it->second.kind, "NO_KEY") << topic;
      EXPECT_EQ(it->second.user_id, endpoint_user_id(topic, writer)) << topic;
    }
}

// What a process opens is what its grant names (the secure runs refuse anything else): every
// topic a process of the run may publish has its writers declared, every one it may subscribe
// to its readers, and nothing is declared that no process opens.
TEST_F(StaticEndpoints, TheFileDeclaresWhatTheProcessesOpenAndNothingElse) {
  const std::vector<int> ids{1, 2, 3, 4};
  const auto declared = parse(static_endpoints_xml(4, kDefaultQos));
  std::set<std::pair<std::string, bool>> opened;
  for (const Grant& g : run_grants(ids)) {
    for (const std::string& t : g.publish) opened.insert({t, true});
    for (const std::string& t : g.subscribe) opened.insert({t, false});
  }
  for (const auto& [topic, writer] : opened)
    EXPECT_TRUE(declared.count({topic, writer})) << (writer ? "writers" : "readers") << " of " << topic
                                                 << " are opened by a process but not declared";
  for (const auto& [key, d] : declared)
    EXPECT_TRUE(opened.count(key)) << (key.second ? "writers" : "readers") << " of " << key.first
                                   << " are declared but no process opens them";
}

TEST_F(StaticEndpoints, EachEndpointHasTheQosOfItsProfile) {
  const auto reliable = parse(static_endpoints_xml(1, "reliable"));
  const auto best_effort = parse(static_endpoints_xml(1, "best_effort"));
  EXPECT_EQ(reliable.at({observation_topic(1), true}).reliability, "RELIABLE_RELIABILITY_QOS");
  EXPECT_EQ(best_effort.at({observation_topic(1), true}).reliability, "BEST_EFFORT_RELIABILITY_QOS");
  EXPECT_EQ(best_effort.at({command_topic(0), false}).reliability, "BEST_EFFORT_RELIABILITY_QOS");
  EXPECT_EQ(reliable.at({kScenarioTopic, true}).durability, "TRANSIENT_LOCAL_DURABILITY_QOS");
  EXPECT_EQ(reliable.at({kScenarioTopic, false}).reliability, "RELIABLE_RELIABILITY_QOS");
  EXPECT_EQ(reliable.at({kClockTopic, true}).reliability, "BEST_EFFORT_RELIABILITY_QOS");
  EXPECT_THROW(static_endpoints_xml(1, "no_such_set"), DdsError);
}

// Two participants under static discovery: matched, and a sample and the durable announcement
// delivered, with the endpoints known from the file alone.
TEST_F(StaticEndpoints, ParticipantsMatchThroughTheFileAlone) {
  const std::string file = std::string(HERD_TEST_RUNS) + "/static_endpoints.xml";
  std::filesystem::create_directories(HERD_TEST_RUNS);
  write_static_endpoints(file, 2, kDefaultQos);
  NodeOptions options;
  options.discovery = kDiscoveryStatic;
  options.static_endpoints = file;
  Node world(173, "herd-world", options), sheep(173, "herd-sheep-2", options);
  auto& obs = world.writer<msg::ObservationPubSubType>(observation_topic(2), world.per_tick(kObservationWriter));
  auto& announce = world.writer<msg::ScenarioAnnouncementPubSubType>(kScenarioTopic, kDurableWriter);
  msg::ScenarioAnnouncement a;
  a.run_id("static");
  ASSERT_TRUE(announce.write(a));
  std::atomic<int> observations{0}, announcements{0};
  auto& reader = sheep.reader<msg::ObservationPubSubType>(observation_topic(2), sheep.per_tick(kObservationReader),
                                                          [&](msg::Observation&, const fdds::SampleInfo&) { ++observations; });
  sheep.reader<msg::ScenarioAnnouncementPubSubType>(kScenarioTopic, kDurableReader,
                                                    [&](msg::ScenarioAnnouncement& s, const fdds::SampleInfo&) {
                                                      if (s.run_id() == "static") ++announcements;
                                                    });
  ASSERT_TRUE(reader.matched().wait_for(1, 10s)) << "no match through the static endpoint file";
  ASSERT_TRUE(obs.matched().wait_for(1, 10s));
  msg::Observation o;
  for (int i = 0; i < 50 && observations == 0; ++i) {
    o.tick(i);
    ASSERT_TRUE(obs.write(o));
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(observations.load(), 0);
  for (int i = 0; i < 100 && announcements == 0; ++i) std::this_thread::sleep_for(20ms);
  EXPECT_EQ(announcements.load(), 1);
  EXPECT_THROW(sheep.writer<msg::ClockPubSubType>("herd/not_in_the_table", kClockWriter), DdsError);
}

TEST_F(StaticEndpoints, StaticDiscoveryWithoutItsFileIsRefused) {
  NodeOptions options;
  options.discovery = kDiscoveryStatic;
  EXPECT_THROW(Node(174, "herd-test", options), DdsError);
  options.static_endpoints = "/nonexistent/static_endpoints.xml";
  EXPECT_THROW(Node(174, "herd-test", options), DdsError);
}

}  // namespace
}  // namespace herd::dds
