// Runs never mix and commands come only from their owner, without DDS Security (label
// `security`): a forged command writer is ignored and counted, two runs started at once take
// different domains, a world that meets another run's world leaves, an agent serves only its run.
#include "security_harness.hpp"

#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <regex>
#include <thread>

namespace herd::test {
namespace {

using namespace std::chrono_literals;

const std::string kOpenField = source("scenarios/open_field.yaml");

// The issue's hijack: an outsider reads the sheepdog's observations and answers each at once on
// herd/cmd/sheepdog with a velocity of its own, tagged with the right run and tick, racing the
// real sheepdog. It never says hello, so the world must ignore every one of its commands.
TEST(Isolation, AForgedCommandWriterIsIgnoredAndCounted) {
  const std::string reference = fresh_dir("iso_forged_ref"), dir = fresh_dir("iso_forged");
  const Result ref = herd_run(kOpenField, 135, reference);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;

  const int domain = 136;
  dds::Node forger(domain, "forger");
  auto& dog = forger.writer<msg::CommandPubSubType>(dds::command_topic(0), forger.per_tick(dds::kCommandWriter));
  auto& sheep2 = forger.writer<msg::CommandPubSubType>(dds::command_topic(2), forger.per_tick(dds::kCommandWriter));
  std::atomic<int> forged{0};
  std::mutex write_mutex;
  forger.reader<msg::ObservationPubSubType>(
      dds::observation_topic(0), forger.per_tick(dds::kObservationReader),
      [&](msg::Observation& o, const dds::fdds::SampleInfo&) {
        msg::Command c;
        c.run_id(o.run_id());
        c.tick(o.tick());
        c.world_sent_ns(o.world_sent_ns());
        msg::Vec2 v;
        v.x(-1.0);
        v.y(0.5);
        c.velocity(v);
        std::lock_guard<std::mutex> lock(write_mutex);
        c.agent(0);
        const bool as_dog = dog.write(c);
        c.agent(3);  // on sheep 2's topic, in sheep 3's name
        const bool as_sheep = sheep2.write(c);
        if (as_dog && as_sheep) ++forged;  // the world can ignore only what was sent
      });
  const Result r = herd_run(kOpenField, domain, dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_GT(forged.load(), 1000) << "the forger did not hear the run";
  const auto s = read_json(dir + "/summary.json");
  EXPECT_GE(s["foreign_commands"].get<int>(), forged.load()) << s.dump(2);
  const std::string events = read_file(dir + "/events.log");
  EXPECT_NE(events.find("foreign writer on herd/cmd/sheepdog: ignored"), std::string::npos) << events;
  EXPECT_NE(events.find("foreign writer on herd/cmd/sheep_2: ignored"), std::string::npos) << events;
  EXPECT_TRUE(read_file(reference + "/trajectory.csv") == read_file(dir + "/trajectory.csv"))
      << "the forged commands changed the trajectory";
  EXPECT_EQ(read_json(reference + "/summary.json")["foreign_commands"].get<int>(), 0);
}

int domain_in(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex(R"(on domain (\d+) \(free)"))) return -1;
  return std::stoi(m[1]);
}

// Two herd run started at the same moment without --domain: each takes a domain of its own
// (here within 140-145, HERD_DOMAIN_RANGE, so as to stay off other tests' domains), and each
// reaches its goal with the trajectory of its own scenario.
TEST(Isolation, TwoRunsAtOnceWithoutDomainTakeTheirOwn) {
  setenv("HERD_DOMAIN_RANGE", "140-145", 1);
  unsetenv("HERD_DOMAIN");
  const std::string a = fresh_dir("iso_two_open_field"), b = fresh_dir("iso_two_corridor");
  const pid_t pa = spawn({bin("herd"), "run", "--transport", "udp", kOpenField, "--out", a, "--no-plot"}, a + ".log");
  const pid_t pb = spawn({bin("herd"), "run", "--transport", "udp", source("scenarios/corridor.yaml"), "--out", b, "--no-plot"}, b + ".log");
  const int ca = wait_for(pa, 240), cb = wait_for(pb, 240);
  unsetenv("HERD_DOMAIN_RANGE");
  const std::string la = read_file(a + ".log"), lb = read_file(b + ".log");
  ASSERT_EQ(ca, 0) << la;
  ASSERT_EQ(cb, 0) << lb;
  const int da = domain_in(la), db = domain_in(lb);
  EXPECT_GE(da, 140) << la;
  EXPECT_GE(db, 140) << lb;
  EXPECT_LE(std::max(da, db), 145);
  EXPECT_NE(da, db);
  for (const auto& [dir, name] : {std::pair{a, std::string("open_field")}, std::pair{b, std::string("corridor")}}) {
    const auto s = read_json(dir + "/summary.json");
    EXPECT_EQ(s["scenario"].get<std::string>(), name);
    EXPECT_TRUE(s["reached_goal"].get<bool>());
    // Its own trajectory: what the in-process reference computes for that scenario.
    expect_matches_local_run(s, load_scenario(source("scenarios/" + name + ".yaml")), name);
  }
}

// Two worlds of different runs on one domain (as when a user forces the same --domain): each
// sees the other's announcement, says so and exits 3 instead of serving both.
TEST(Isolation, AWorldThatMeetsAnotherRunExitsThree) {
  const std::string dir = fresh_dir("iso_rival");
  const std::vector<std::string> world{bin("herd-world"), "--scenario", kOpenField, "--domain", "137",
                                       "--startup-timeout", "60"};
  auto with = [&](const std::string& id) {
    auto argv = world;
    argv.insert(argv.end(), {"--out", dir + "/" + id, "--run-id", id});
    return argv;
  };
  const pid_t first = spawn(with("aaaa"), dir + "/aaaa.log");
  std::this_thread::sleep_for(1s);
  const Result second = run(with("bbbb"), 30);
  EXPECT_EQ(second.exit_code, 3) << second.output;
  EXPECT_NE(second.output.find("another run (id aaaa"), std::string::npos) << second.output;
  EXPECT_EQ(wait_for(first, 30), 3) << read_file(dir + "/aaaa.log");
  EXPECT_NE(read_file(dir + "/aaaa.log").find("another run (id bbbb"), std::string::npos);
}

// An agent told its run id ignores the world of any other run.
TEST(Isolation, AnAgentServesOnlyItsRun) {
  const std::string dir = fresh_dir("iso_run_id");
  const pid_t world = spawn({bin("herd-world"), "--scenario", kOpenField, "--out", dir + "/w", "--domain", "138",
                             "--run-id", "cafe", "--startup-timeout", "30"},
                            dir + "/world.log");
  const Result other = run({bin("herd-sheep"), "--id", "1", "--domain", "138", "--run-id", "beef", "--wait", "4"}, 30);
  EXPECT_EQ(other.exit_code, 3) << other.output;
  EXPECT_NE(other.output.find("for run beef"), std::string::npos) << other.output;
  // The same sheep with the right id gets the scenario (and waits to be served).
  const pid_t mine = spawn({bin("herd-sheep"), "--id", "1", "--domain", "138", "--run-id", "cafe"}, dir + "/mine.log");
  bool got = false;
  for (int i = 0; i < 200 && !got; ++i) {
    got = read_file(dir + "/mine.log").find("(run cafe)") != std::string::npos;
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(got) << read_file(dir + "/mine.log");
  kill(mine, SIGTERM);
  kill(world, SIGTERM);
  wait_for(mine, 15);
  wait_for(world, 15);
}

}  // namespace
}  // namespace herd::test
