// Fault injection with real processes over a real (UDP) DDS transport: measured loss against
// configured loss, reliable against best-effort under loss, determinism under a fault plan,
// crashes with restarts, a partition, and bad fault plans.
#include "harness.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <thread>

namespace herd::test {
namespace {

namespace fs = std::filesystem;

/// open_field with max_time (and optionally a fixed deadline) changed, written into dir.
std::string short_open_field(const std::string& dir, double max_time, const std::string& deadline_ms = "") {
  std::string text = read_file(source("scenarios/open_field.yaml"));
  const std::string from = "max_time: 300";
  std::string to = "max_time: " + std::to_string(max_time);
  if (!deadline_ms.empty()) to += ", deadline_ms: " + deadline_ms;
  text.replace(text.find(from), from.size(), to);
  const std::string file = dir + "/scenario.yaml";
  write_file(file, text);
  return file;
}

std::string loss_plan(const std::string& dir, double loss, const std::string& from = "any",
                      const std::string& to = "world") {
  std::ostringstream s;
  s << "faults:\n  seed: 11\n  links:\n";
  if (loss > 0) s << "    - {from: " << from << ", to: " << to << ", loss: " << loss << "}\n";
  else s << "    []\n";
  std::string text = s.str();
  if (loss <= 0) text = "faults:\n  seed: 11\n  links: []\n";
  const std::string file = dir + "/faults.in.yaml";
  write_file(file, text);
  return file;
}

nlohmann::json run_with(const std::string& scenario, const std::string& faults, const std::string& qos, int domain,
                        const std::string& dir, int expected_exit) {
  const Result r = run({bin("herd"), "run", scenario, "--out", dir + "/run", "--domain", std::to_string(domain),
                        "--qos", qos, "--faults", faults, "--no-plot"});
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  return read_json(dir + "/run/summary.json");
}

class MeasuredLoss : public ::testing::TestWithParam<double> {};

TEST_P(MeasuredLoss, MatchesTheConfiguredLossOnABestEffortLink) {
  const double loss = GetParam();
  const std::string dir = fresh_dir("measured_loss_" + std::to_string(int(loss * 100)));
  const auto s = run_with(short_open_field(dir, 10), loss_plan(dir, loss), "best_effort",
                          loss < 0.2 ? 50 : 51, dir, 1);
  const auto& c = s["links"]["command"];
  ASSERT_GT(c["sent"].get<int>(), 4000);
  EXPECT_NEAR(c["loss_ratio"].get<double>(), loss, 0.03) << c.dump();
  // Only commands (agent -> world) cross the faulty link.
  EXPECT_EQ(s["links"]["observation"]["lost"].get<int>(), 0);
  EXPECT_EQ(s["transport"].get<std::string>(), "udp+faults");
}

INSTANTIATE_TEST_SUITE_P(Faults, MeasuredLoss, ::testing::Values(0.1, 0.3));

TEST(Faults, ReliableLosesNoCommandButPaysInLatencyBestEffortMisses) {
  const std::string dir0 = fresh_dir("reliable_0"), dir30 = fresh_dir("reliable_30"), be = fresh_dir("best_effort_30");
  const auto clean = run_with(short_open_field(dir0, 10), loss_plan(dir0, 0.0), "reliable", 52, dir0, 1);
  const auto lossy = run_with(short_open_field(dir30, 10), loss_plan(dir30, 0.3), "reliable", 53, dir30, 1);
  const auto lossy_be = run_with(short_open_field(be, 10), loss_plan(be, 0.3), "best_effort", 54, be, 1);

  EXPECT_EQ(lossy["links"]["command"]["lost"].get<int>(), 0) << lossy["links"].dump();
  EXPECT_GT(lossy["rtt_us"]["p99"].get<double>(), clean["rtt_us"]["p99"].get<double>());
  EXPECT_GT(lossy_be["links"]["command"]["lost"].get<int>(), 0);
  EXPECT_GT(lossy_be["commands_missed"].get<int>(), 0);

  // latency.csv: one row per tick and agent that says what became of the command.
  const std::string csv = read_file(be + "/run/latency.csv");
  EXPECT_EQ(csv.rfind("tick,agent,rtt_us,agent_us,status\n", 0), 0u);
  EXPECT_NE(csv.find(",ok\n"), std::string::npos);
  EXPECT_NE(csv.find(",lost\n"), std::string::npos);
}

TEST(Faults, LockstepUnderTheSameFaultPlanGivesTheSameTrajectory) {
  const std::string a = fresh_dir("fault_determinism_a"), b = fresh_dir("fault_determinism_b");
  // A generous fixed deadline: what arrives is decided by the seeded loss model alone.
  run_with(short_open_field(a, 3, "50"), loss_plan(a, 0.1), "best_effort", 55, a, 1);
  run_with(short_open_field(b, 3, "50"), loss_plan(b, 0.1), "best_effort", 56, b, 1);
  const std::string ta = read_file(a + "/run/trajectory.csv");
  ASSERT_GT(ta.size(), 1000u);
  EXPECT_TRUE(ta == read_file(b + "/run/trajectory.csv")) << "same plan, different trajectories";
  EXPECT_EQ(read_json(a + "/run/summary.json")["state_digest"], read_json(b + "/run/summary.json")["state_digest"])
      << "same plan, different states";
  EXPECT_GT(read_json(a + "/run/summary.json")["commands_missed"].get<int>(), 0);
}

TEST(Faults, CrashedAgentsRestartTheSheepdogResumesAndAPartitionHeals) {
  const std::string dir = fresh_dir("crashes");
  const std::string plan = dir + "/crash.yaml";
  write_file(plan, R"(faults:
  seed: 3
  crashes:
    - {process: sheep-3, at: 5.0, restart_after: 2.0}
    - {process: sheepdog, at: 25.0, restart_after: 1.0}
  partitions:
    - {processes: [sheep-1], from: 40.0, to: 41.0}
)");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir + "/run", "--domain",
                        "57", "--faults", plan, "--no-plot"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string events = read_file(dir + "/run/events.log");
  for (const char* line : {"agent lost: sheep-3", "agent back: sheep-3", "agent lost: sheepdog",
                           "agent back: sheepdog", "partition sheep-1", "agent back: sheep-1"})
    EXPECT_NE(events.find(line), std::string::npos) << line << "\n" << events;
  // The restarted sheepdog carries on with the waypoint it had, not the first one.
  const std::string dog = read_file(dir + "/run/logs/sheepdog.restart1.log");
  EXPECT_NE(dog.find("resumed at"), std::string::npos) << dog;
  EXPECT_EQ(dog.find("towards waypoint 1\n"), std::string::npos) << dog;
  const auto s = read_json(dir + "/run/summary.json");
  ASSERT_EQ(s["fault_windows"].size(), 3u) << s["fault_windows"].dump();
  EXPECT_NEAR(s["fault_windows"][0]["from"].get<double>(), 5.0, 0.5);
  EXPECT_TRUE(s["reached_goal"].get<bool>());
  for (const char* name : {"herd-world", "herd-sheep", "herd-sheepdog"})
    EXPECT_TRUE(find_processes({name, "57"}).empty()) << name << " left behind";
}


// Without a supervisor to tell it, the world notices a killed agent through DDS liveliness alone,
// keeps simulating, and takes the agent back when a new process for it says hello.
TEST(Faults, WorldNoticesALostAgentThroughLivelinessAndTakesItBack) {
  const std::string dir = fresh_dir("liveliness");
  const std::string d = "49";
  const std::string plan = loss_plan(dir, 0.0);  // UDP: a killed process leaves no shared memory behind
  auto agent = [&](const std::string& name, std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--domain", d, "--faults", plan});
    return spawn(argv, dir + "/" + name + ".log");
  };
  const pid_t world = spawn({bin("herd-world"), "--scenario", source("scenarios/open_field.yaml"), "--out", dir + "/run",
                             "--mode", "realtime", "--domain", d, "--faults", plan},
                            dir + "/world.log");
  std::vector<pid_t> others{agent("sheepdog", {bin("herd-sheepdog")})};
  for (const char* id : {"1", "3", "4"}) others.push_back(agent(std::string("sheep-") + id, {bin("herd-sheep"), "--id", id}));
  pid_t victim = agent("sheep-2", {bin("herd-sheep"), "--id", "2"});
  const std::string events = dir + "/run/events.log";
  auto wait_for_line = [&](const std::string& line, int seconds) {
    for (int i = 0; i < seconds * 10; ++i) {
      if (read_file(events).find(line) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  };
  ASSERT_TRUE(wait_for_line("all agents present", 30)) << read_file(dir + "/world.log");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(victim, SIGKILL);
  wait_for(victim, 5);
  EXPECT_TRUE(wait_for_line("liveliness: sheep-2 lost", 10)) << read_file(events);
  EXPECT_TRUE(wait_for_line("agent lost: sheep-2", 1)) << read_file(events);
  victim = agent("sheep-2-again", {bin("herd-sheep"), "--id", "2"});
  EXPECT_TRUE(wait_for_line("agent back: sheep-2", 20)) << read_file(events);
  kill(world, SIGTERM);
  wait_for(world, 15);
  for (pid_t p : others) wait_for(p, 15);
  wait_for(victim, 15);
  EXPECT_TRUE(find_processes({"herd-sheep", d}).empty());
}

struct BadPlan {
  const char* name;
  const char* text;
  const char* field;
};
void PrintTo(const BadPlan& c, std::ostream* os) { *os << c.name; }

class BadFaultPlan : public ::testing::TestWithParam<BadPlan> {};

TEST_P(BadFaultPlan, ExitsTwoNamingTheField) {
  const BadPlan& c = GetParam();
  const std::string dir = fresh_dir(std::string("bad_plan_") + c.name);
  write_file(dir + "/plan.yaml", c.text);
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir + "/run", "--domain",
                        "58", "--faults", dir + "/plan.yaml", "--no-plot"},
                       30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/plan.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.field), std::string::npos) << r.output;
  EXPECT_TRUE(find_processes({"herd-world", "58"}).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Faults, BadFaultPlan,
    ::testing::Values(
        BadPlan{"unknown_process", "faults:\n  crashes:\n    - {process: sheep-9, at: 1.0}\n", "faults.crashes[0].process"},
        BadPlan{"probability", "faults:\n  links:\n    - {from: any, to: world, loss: 1.5}\n", "faults.links[0].loss"},
        BadPlan{"negative_time", "faults:\n  crashes:\n    - {process: sheep-1, at: -2.0}\n", "faults.crashes[0].at"},
        BadPlan{"unknown_key", "faults:\n  seed: 1\n  linkz: []\n", "linkz"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace herd::test
