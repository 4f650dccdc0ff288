// Size (ctest label `scale`): a generated 36-sheep formation through real processes reaches its
// goal with nothing lost or missed, 100 sheep start and run 5 s with nothing lost, and a killed
// sheep is named within 2 s: among 64 by the world alone (through DDS, with a discovery server and
// with the unicast star), among 100 under the star, among 36 by herd run's supervisor; 16 sheep
// keep the reliable set under loss.
#include "harness.hpp"

#include "herd/dds/discovery_server.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace herd::test {
namespace {

using Clock = std::chrono::steady_clock;

std::string generated(const std::string& dir, int sheep) {
  const std::string file = dir + "/formation.yaml";
  const Result r = run({bin("herd"), "generate", "--sheep", std::to_string(sheep), "--seed", "1", "--out", file}, 60);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return file;
}

/// The generated formation with max_time cut to `seconds` (herd generate's own depends on the size).
std::string generated_short(const std::string& dir, int sheep, int seconds) {
  std::string text = read_file(generated(dir, sheep));
  const std::string key = "max_time: ";
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos) << "herd generate no longer writes '" << key << "'";
  if (at != std::string::npos) {
    const auto end = text.find_first_not_of("0123456789.", at + key.size());
    text.replace(at + key.size(), end - at - key.size(), std::to_string(seconds));
  }
  write_file(dir + "/short.yaml", text);
  return dir + "/short.yaml";
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Scale, ThirtySixSheepReachTheGoalWithNothingLostOrMissed) {
  const std::string dir = fresh_dir("scale36");
  const Result r = run({bin("herd"), "run", generated(dir, 36), "--out", dir + "/run", "--domain", "64", "--no-plot"},
                       900);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s["reached_goal"].get<bool>()) << s.dump();
  EXPECT_EQ(s["commands_missed"].get<int>(), 0);
  EXPECT_EQ(s["processes"].size(), 39u);  // 36 sheep, the sheepdog, the world and herd itself
  EXPECT_EQ(s["discovery"].get<std::string>().rfind("server", 0), 0u) << "36 sheep should get a discovery server";
  const std::string events = read_file(dir + "/run/events.log");
  EXPECT_EQ(count(events, "agent lost"), 0) << events;
}

// 100 sheep start (herd run's default discovery at that size, the unicast star around the world)
// and tick for 5 s of simulated time with no agent lost and no command missed.
TEST(Scale, AHundredSheepStartAndRunFiveSecondsWithNothingLost) {
  const std::string dir = fresh_dir("scale100");
  const Result r = run({bin("herd"), "run", generated_short(dir, 100, 5), "--out", dir + "/run", "--domain", "181",
                        "--no-plot", "--startup-timeout", "60"},
                       600);
  EXPECT_EQ(r.exit_code, 1) << r.output;  // max_time reached
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["discovery"].get<std::string>().rfind("star", 0), 0u) << "100 sheep should discover as a star";
  // herd run's reader of herd/control is in the static endpoint file: it heard RUN_TICKING.
  EXPECT_GT(s.value("cpu_per_tick_ms", 0.0), 0.0) << "no cost per tick: herd run missed RUN_TICKING";
  EXPECT_GE(s["sim_time_s"].get<double>(), 5.0 - 1e-6) << s.dump();
  EXPECT_EQ(s["commands_missed"].get<int>(), 0);
  EXPECT_EQ(s["processes"].size(), 103u);  // 100 sheep, the sheepdog, the world and herd itself
  const std::string events = read_file(dir + "/run/events.log");
  EXPECT_EQ(count(events, "agent lost"), 0) << events;
}

// From 16 sheep herd run takes reliable_large, which repairs a lost sample only at its 100 ms
// heartbeat; under a plan that loses messages it must keep reliable, or the run crawls.
TEST(Scale, SixteenSheepKeepTheReliableSetUnderALossyPlanAndOnlyThere) {
  const std::string dir = fresh_dir("scale16_qos");
  std::string text = read_file(generated(dir, 16));
  const std::string full = "max_time: 120";
  const auto at = text.find(full);
  ASSERT_NE(at, std::string::npos) << "herd generate no longer writes '" << full << "'";
  text.replace(at, full.size(), "max_time: 3");
  write_file(dir + "/short.yaml", text);
  write_file(dir + "/loss.yaml", "faults:\n  seed: 1\n  links:\n    - {from: any, to: any, loss: 0.05}\n");
  auto qos_of = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> argv{bin("herd"), "run", dir + "/short.yaml", "--out", dir + "/" + name, "--domain",
                                  "67", "--no-plot"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const Result r = run(argv, 300);
    EXPECT_EQ(r.exit_code, 1) << r.output;  // max_time reached
    return read_json(dir + "/" + name + "/summary.json")["qos"].get<std::string>();
  };
  EXPECT_EQ(qos_of("lossy", {"--faults", dir + "/loss.yaml"}), "reliable");
  EXPECT_EQ(qos_of("clean", {}), "reliable_large");
}

/// Waits for `text` in `file` and returns how long after `since` it appeared (-1: not within 10 s).
double seconds_until(const std::string& file, const std::string& text, Clock::time_point since) {
  while (Clock::now() - since < std::chrono::seconds(10)) {
    if (read_file(file).find(text) != std::string::npos)
      return std::chrono::duration<double>(Clock::now() - since).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

/// The processes of a run of `sheep` sheep started by hand on `domain`, discovering as `extra` says.
struct HandRun {
  pid_t world = -1;
  std::vector<pid_t> agents;  ///< the sheepdog, then sheep 1..sheep
};

HandRun start_by_hand(const std::string& dir, const std::string& d, const std::vector<std::string>& extra,
                      int sheep = 64) {
  const std::string scenario = generated(dir, sheep);
  auto with = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  HandRun h;
  h.world = spawn(with({bin("herd-world"), "--scenario", scenario, "--out", dir + "/run", "--mode", "realtime",
                        "--domain", d, "--qos", "reliable_large"}),
                  dir + "/world.log");
  h.agents.push_back(spawn(with({bin("herd-sheepdog"), "--domain", d, "--qos", "reliable_large"}), dir + "/sheepdog.log"));
  for (int id = 1; id <= sheep; ++id)
    h.agents.push_back(spawn(with({bin("herd-sheep"), "--id", std::to_string(id), "--domain", d, "--qos",
                                   "reliable_large"}),
                             dir + "/sheep-" + std::to_string(id) + ".log"));
  return h;
}

/// Kills sheep 7 once all are present: the world names it, and it alone, within 2 s.
void expect_killed_sheep_named(const std::string& dir, HandRun& h) {
  const std::string events = dir + "/run/events.log";
  ASSERT_TRUE(wait_for_text(events, "all agents present", 60)) << read_file(dir + "/world.log");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const pid_t victim = h.agents[7];  // sheep 7
  const auto killed = Clock::now();
  kill(victim, SIGKILL);
  const double noticed = seconds_until(events, "agent lost: sheep-7", killed);
  EXPECT_GE(noticed, 0.0) << read_file(events);
  EXPECT_LE(noticed, 2.0) << read_file(events);
  const std::string text = read_file(events);
  EXPECT_EQ(count(text, "agent lost"), 1) << "only the killed sheep is lost:\n" << text;
}

void stop_by_hand(const std::string& d, HandRun& h) {
  kill(h.world, SIGTERM);
  EXPECT_EQ(wait_for(h.world, 20), 3);
  for (pid_t p : h.agents) wait_for(p, 20);
  EXPECT_TRUE(find_processes({"herd-sheep", d}).empty());
}

// The world with no supervisor beside it: it learns of the death from DDS alone, when the dead
// participant's lease runs out at the discovery server.
TEST(Scale, AKilledSheepAmongSixtyFourIsNamedByTheWorldWithinTwoSeconds) {
  const std::string dir = fresh_dir("scale64_kill_world");
  const std::string d = "65";
  dds::DiscoveryServer server(65);
  setenv("ROS_DISCOVERY_SERVER", server.locator().c_str(), 1);
  HandRun h = start_by_hand(dir, d, {});
  unsetenv("ROS_DISCOVERY_SERVER");
  expect_killed_sheep_named(dir, h);
  stop_by_hand(d, h);
}

// The same under the unicast star with static endpoints (herd run's discovery from 64 sheep): the
// dead participant's lease runs out at the world itself, the hub.
/// Starts `sheep` sheep by hand under the star, kills one, and stops the rest.
void expect_killed_sheep_named_under_the_star(const std::string& name, const std::string& d, int sheep) {
  const std::string dir = fresh_dir(name);
  const std::string hub = "127.0.0.1:" + std::to_string(dds::free_udp_port("127.0.0.1"));
  const std::string endpoints = dir + "/static_endpoints.xml";
  const Result r = run({bin("herd-static-endpoints"), "--sheep", std::to_string(sheep), "--qos", "reliable_large",
                        "--out", endpoints},
                       60);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  HandRun h = start_by_hand(dir, d, {"--hub", hub, "--discovery", "static", "--static-endpoints", endpoints}, sheep);
  expect_killed_sheep_named(dir, h);
  stop_by_hand(d, h);
}

TEST(Scale, AKilledSheepAmongSixtyFourIsNamedByTheWorldWithinTwoSecondsUnderTheStar) {
  expect_killed_sheep_named_under_the_star("scale64_kill_star", "182", 64);
}

TEST(Scale, AKilledSheepAmongAHundredIsNamedByTheWorldWithinTwoSecondsUnderTheStar) {
  expect_killed_sheep_named_under_the_star("scale100_kill_star", "191", 100);
}

TEST(Scale, AKilledSheepAmongThirtySixIsNamedByHerdRunWithinTwoSeconds) {
  const std::string dir = fresh_dir("scale36_kill_run");
  const std::string d = "66";
  const pid_t herd = spawn({bin("herd"), "run", generated(dir, 36), "--out", dir + "/run", "--domain", d, "--mode",
                            "realtime", "--no-plot"},
                           dir + "/herd.log");
  ASSERT_TRUE(wait_for_text(dir + "/run/events.log", "all agents present", 60)) << read_file(dir + "/herd.log");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto victims = find_processes({"herd-sheep", "--id", "12", d});
  ASSERT_EQ(victims.size(), 1u);
  const auto killed = Clock::now();
  kill(victims[0], SIGKILL);
  const double named = seconds_until(dir + "/herd.log", "sheep-12 died", killed);
  EXPECT_GE(named, 0.0) << read_file(dir + "/herd.log");
  EXPECT_LE(named, 2.0);
  EXPECT_EQ(wait_for(herd, 30), 3);
  for (const char* name : {"herd-world", "herd-sheep", "herd-sheepdog"})
    EXPECT_TRUE(find_processes({name, d}).empty()) << name << " left behind";
}

}  // namespace
}  // namespace herd::test
