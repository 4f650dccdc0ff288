// The end of a run over DDS: no process deletes its participant. A deleted participant announces
// that it left and every process that hears it removes it, and in Fast DDS 2.9.1 a removal can
// race a lease timer and abort (PDP.cpp:1140); a participant that just stops is dropped by its
// lease timer, which races nothing. A spy participant on the run's domain sees how each left.
#include "harness.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace herd::test {
namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;

// The first line of `text` that contains `what`; empty when none does.
std::string line_with(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find(what) != std::string::npos) return line;
  return "";
}

// How each participant named herd-* left: "removed" (it deleted its participant), "dropped" (its
// lease ran out), "" while it is there.
class Spy : public fdds::DomainParticipantListener {
 public:
  explicit Spy(int domain) {
    fdds::DomainParticipantQos qos;
    qos.name("teardown-spy");
    qos.transport().use_builtin_transports = false;  // UDP only, as the run's processes
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos, this);
  }
  ~Spy() override {
    if (participant_) fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool ok() const { return participant_ != nullptr; }

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string name = info.info.m_participantName.to_string();
    if (name.rfind("herd-", 0) != 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    const std::string key = name + " " + guid.str();
    if (info.status == Status::DISCOVERED_PARTICIPANT) left_[key] = "";
    if (info.status == Status::REMOVED_PARTICIPANT) left_[key] = "removed";
    if (info.status == Status::DROPPED_PARTICIPANT) left_[key] = "dropped";
  }

  std::map<std::string, std::string> left() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return left_;
  }
  bool all_gone() const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, how] : left_)
      if (how.empty()) return false;
    return true;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> left_;
};

struct Case {
  const char* discovery;
  int domain;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.discovery; }

class Teardown : public ::testing::TestWithParam<Case> {};

// Each agent ends on the world's second end announcement, the one it makes once every reader
// acknowledged the first: not on the world's lease running out, 1.5 s later.
TEST_P(Teardown, EveryAgentEndsOnTheWorldsSecondAnnouncement) {
  const Case c = GetParam();
  const std::string dir = fresh_dir(std::string("teardown_") + c.discovery);
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                        std::to_string(c.domain), "--discovery", c.discovery, "--transport", "udp",
                        "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string world = line_with(r.output, "[world] [info] the end was acknowledged by");
  EXPECT_NE(world.find("by every reader"), std::string::npos) << r.output;
  EXPECT_NE(world.find("announced again for the agents to end"), std::string::npos) << world;
  EXPECT_FALSE(line_with(r.output, "every process of the run ended").empty()) << r.output;
  int agents = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir + "/logs")) {
    if (e.path().filename() == "world.log") continue;
    const std::string log = read_file(e.path().string());
    EXPECT_FALSE(line_with(log, "the world closed the run").empty()) << e.path() << ":\n" << log;
    ++agents;
  }
  EXPECT_EQ(agents, 5) << "4 sheep and the sheepdog";
}

INSTANTIATE_TEST_SUITE_P(Discovery, Teardown, ::testing::Values(Case{"star", 75}, Case{"simple", 76}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.discovery); });

// With multicast discovery a participant beside the run sees every process of it: each one's
// participant is dropped when its lease runs out, none removed as a participant that left.
TEST(TeardownSpy, NoProcessOfTheRunDeletesItsParticipant) {
  const int domain = 77;
  Spy spy(domain);
  ASSERT_TRUE(spy.ok());
  const std::string dir = fresh_dir("teardown_spy");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                        std::to_string(domain), "--discovery", "simple", "--transport", "udp", "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The lease is 1.5 s (config/herd_profiles.xml).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(6);
  while (!spy.all_gone() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto left = spy.left();
  EXPECT_EQ(left.size(), 7u) << "the world, 4 sheep, the sheepdog and herd run's own participant";
  for (const auto& [name, how] : left) EXPECT_EQ(how, "dropped") << name;
}

}  // namespace
}  // namespace herd::test
