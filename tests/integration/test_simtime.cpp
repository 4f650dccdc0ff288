// The network in simulated time through real processes: a simulated delay reaches the laws, the
// same plan gives the same bytes (also under a CPU hog, and --in-process), delay 0 is no plan,
// and the ages in the outputs are the planned delay.
#include "harness.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <string>
#include <vector>

namespace herd::test {
namespace {

/// open_field cut to `max_time` seconds, written into dir.
std::string short_open_field(const std::string& dir, double max_time) {
  std::string text = read_file(source("scenarios/open_field.yaml"));
  const std::string from = "max_time: 300";
  text.replace(text.find(from), from.size(), "max_time: " + std::to_string(max_time));
  write_file(dir + "/scenario.yaml", text);
  return dir + "/scenario.yaml";
}

std::string simulated_plan(const std::string& dir, const std::string& link) {
  write_file(dir + "/plan.yaml", "faults:\n  seed: 5\n  links:\n    - {from: any, to: any, " + link + ", clock: simulated}\n");
  return dir + "/plan.yaml";
}

/// herd run (over DDS on `domain`, or --in-process when domain < 0) into dir/NAME.
std::string run_into(const std::string& dir, const std::string& name, const std::string& scenario,
                     const std::string& plan, int domain) {
  std::vector<std::string> argv{bin("herd"), "run", scenario, "--out", dir + "/" + name, "--no-plot"};
  if (!plan.empty()) argv.insert(argv.end(), {"--faults", plan});
  if (domain < 0) argv.push_back("--in-process");
  else argv.insert(argv.end(), {"--domain", std::to_string(domain)});
  const Result r = run(argv);
  EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;  // max_time reached
  return read_file(dir + "/" + name + "/trajectory.csv");
}

/// Two busy loops for as long as it lives: the machine the run shares is loaded.
struct CpuHog {
  std::vector<pid_t> pids;
  explicit CpuHog(const std::string& dir) {
    for (int i = 0; i < 2; ++i)
      pids.push_back(spawn({"/bin/sh", "-c", "while :; do :; done"}, dir + "/hog" + std::to_string(i) + ".log"));
  }
  ~CpuHog() {
    for (pid_t p : pids) {
      ::kill(p, SIGKILL);
      wait_for(p, 5);
    }
  }
};

TEST(SimulatedTime, ADelayReachesTheLawsAndTheSamePlanGivesTheSameBytes) {
  const std::string dir = fresh_dir("simtime_delay");
  const std::string scenario = short_open_field(dir, 4), plan = simulated_plan(dir, "delay_ms: 100");
  const std::string plain = run_into(dir, "plain", scenario, "", -1);
  const std::string a = run_into(dir, "a", scenario, plan, 160);
  std::string b;
  {
    const CpuHog hog(dir);
    b = run_into(dir, "b", scenario, plan, 161);
  }
  const std::string here = run_into(dir, "here", scenario, plan, -1);
  ASSERT_GT(a.size(), 10000u);
  EXPECT_FALSE(a == plain) << "a 100 ms delay in simulated time left the trajectory as it was";
  EXPECT_TRUE(a == b) << "the same plan gave different trajectories (the second under a CPU hog)";
  EXPECT_TRUE(a == here) << "the world and --in-process disagree under the same plan";
  EXPECT_TRUE(read_file(dir + "/a/ages.csv") == read_file(dir + "/here/ages.csv"));

  // Every row: the agent acted on a state 100 ms old, and the world applied a command sent
  // 100 ms before (each tick one arrives).
  const std::string ages = read_file(dir + "/a/ages.csv");
  ASSERT_EQ(ages.rfind("tick,agent,observation_age_ms,command_age_ms\n", 0), 0u);
  std::size_t rows = 0;
  for (std::size_t at = ages.find('\n') + 1; at < ages.size(); at = ages.find('\n', at) + 1, ++rows)
    ASSERT_NE(ages.substr(at, ages.find('\n', at) - at).find(",100.000,100.000"), std::string::npos)
        << ages.substr(at, 80);
  EXPECT_GT(rows, 1500u);  // 5 agents from tick 20 (the first command arrives then) to 400
  const auto s = read_json(dir + "/a/summary.json");
  EXPECT_EQ(s["simulated_network"]["observation_age_ms"]["p50"].get<double>(), 100.0) << s.dump();
  EXPECT_EQ(s["simulated_network"]["command_age_ms"]["max"].get<double>(), 100.0) << s.dump();
}

TEST(SimulatedTime, DelayZeroLossZeroIsTheRunWithoutAPlan) {
  const std::string dir = fresh_dir("simtime_zero");
  const std::string scenario = short_open_field(dir, 4), plan = simulated_plan(dir, "delay_ms: 0, loss: 0");
  const std::string plain = run_into(dir, "plain", scenario, "", 162);
  const std::string zero = run_into(dir, "zero", scenario, plan, 162);
  ASSERT_GT(plain.size(), 10000u);
  EXPECT_TRUE(plain == zero) << "delay 0 and loss 0 in simulated time changed the trajectory";
  EXPECT_EQ(read_json(dir + "/plain/summary.json")["state_digest"], read_json(dir + "/zero/summary.json")["state_digest"])
      << "delay 0 and loss 0 in simulated time changed the states";
}

// Wire-level loss under reliable: nothing is lost for good, the world waits for the repair, and a
// crash acts at its planned tick, so two runs give the same bytes whatever the machine does.
TEST(SimulatedTime, WireLossUnderReliableAndAPlannedCrashRepeat) {
  const std::string dir = fresh_dir("simtime_wire");
  const std::string scenario = short_open_field(dir, 15);
  write_file(dir + "/loss.yaml", "faults:\n  seed: 3\n  links:\n    - {from: any, to: any, loss: 0.1}\n");
  write_file(dir + "/crash.yaml", "faults:\n  seed: 3\n  links:\n    - {from: any, to: any, loss: 0.1}\n"
                                  "  crashes:\n    - {process: sheepdog, at: 5.0, restart_after: 2.0}\n");
  auto wire = [&](const std::string& name, const std::string& plan) {
    const Result r = run({bin("herd"), "run", scenario, "--out", dir + "/" + name, "--no-plot", "--qos", "reliable",
                          "--faults", plan, "--domain", "164"});
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    return read_file(dir + "/" + name + "/trajectory.csv");
  };
  const std::string a = wire("loss_a", dir + "/loss.yaml"), b = wire("loss_b", dir + "/loss.yaml");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "10 % loss under reliable: two runs, different trajectories";
  const auto s = read_json(dir + "/loss_a/summary.json");
  EXPECT_EQ(s["commands_missed"].get<int>(), 0) << s.dump();
  EXPECT_GT(s["links"]["command"]["rtt_us"]["p99"].get<double>(), 0.0);
  EXPECT_TRUE(s["deterministic"]["by_construction"].get<bool>()) << s["deterministic"].dump();
  EXPECT_EQ(s["transport"].get<std::string>(), "udp+faults");

  const std::string c = wire("crash_a", dir + "/crash.yaml"), d = wire("crash_b", dir + "/crash.yaml");
  EXPECT_FALSE(c == a) << "the crash changed nothing";
  EXPECT_TRUE(c == d) << "10 % loss and a sheepdog crash: two runs, different trajectories";
  const std::string events = read_file(dir + "/crash_a/events.log");
  EXPECT_NE(events.find("agent lost: sheepdog (crashed as planned)"), std::string::npos) << events;
  EXPECT_NE(events.find("agent back: sheepdog (restarted as planned)"), std::string::npos) << events;
}

TEST(SimulatedTime, BestEffortOnTheWireSaysItIsNotRepeatable) {
  const std::string dir = fresh_dir("simtime_best_effort");
  write_file(dir + "/loss.yaml", "faults:\n  seed: 3\n  links:\n    - {from: any, to: world, loss: 0.1}\n");
  const Result r = run({bin("herd"), "run", short_open_field(dir, 2), "--out", dir + "/run", "--no-plot", "--qos",
                        "best_effort", "--faults", dir + "/loss.yaml", "--domain", "163"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_FALSE(s["deterministic"]["by_construction"].get<bool>()) << s.dump();
  EXPECT_NE(s["deterministic"]["why"].get<std::string>().find("best effort"), std::string::npos);
}

TEST(SimulatedTime, RealtimeWithASimulatedLinkIsBadInput) {
  const std::string dir = fresh_dir("simtime_realtime");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir + "/run", "--no-plot",
                        "--mode", "realtime", "--faults", simulated_plan(dir, "delay_ms: 10"), "--domain", "164"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("faults.links[].clock"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace herd::test
