// Whole runs as separate processes over DDS: the scenarios reach their goals, and lockstep is
// deterministic and equal to the in-process reference.
#include "harness.hpp"


#include <gtest/gtest.h>

#include <filesystem>

namespace herd::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json run_scenario(const std::string& scenario, int domain, const std::string& dir,
                            int expected_exit, bool plot = false) {
  std::vector<std::string> argv{bin("herd"), "run", source("scenarios/" + scenario + ".yaml"), "--out", dir,
                                "--domain", std::to_string(domain)};
  if (!plot) argv.push_back("--no-plot");
  const Result r = run(argv);
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  return read_json(dir + "/summary.json");
}

void expect_clean_goal(const nlohmann::json& s) {
  EXPECT_TRUE(s["reached_goal"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["max_distortion"].get<double>(), 0.05);
  EXPECT_EQ(s["contacts"].get<int>(), 0);
  EXPECT_EQ(s["commands_missed"].get<int>(), 0);
  EXPECT_GT(s["rtt_us"]["samples"].get<int>(), 0);
}

TEST(Runs, OpenFieldReachesGoalIntactWithPlot) {
  const std::string dir = fresh_dir("open_field");
  const auto s = run_scenario("open_field", 21, dir, 0, /*plot=*/true);
  expect_clean_goal(s);
  // herd run heard the world's RUN_TICKING on herd/control: the cost per tick counts from there.
  EXPECT_GT(s.value("cpu_per_tick_ms", 0.0), 0.0) << s.dump(2);
  EXPECT_GT(fs::file_size(dir + "/trajectory.png"), 10000u);
  for (const char* f : {"trajectory.csv", "plan.json", "events.log"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const std::string events = read_file(dir + "/events.log");
  EXPECT_NE(events.find("startup"), std::string::npos);
  EXPECT_NE(events.find("phase pushing"), std::string::npos);
  EXPECT_NE(events.find("end: goal reached"), std::string::npos);
}

TEST(Runs, CorridorReachesGoalIntact) {
  expect_clean_goal(run_scenario("corridor", 22, fresh_dir("corridor"), 0));
}

TEST(Runs, LeaderFollowerReachesGoal) {
  const auto s = run_scenario("leader_follower", 23, fresh_dir("leader_follower"), 0);
  EXPECT_TRUE(s["reached_goal"].get<bool>());
}

TEST(Runs, LargeFormationReachesGoal) {
  const auto s = run_scenario("large_formation", 24, fresh_dir("large_formation"), 0);
  EXPECT_TRUE(s["reached_goal"].get<bool>());
  EXPECT_GE(s["processes"].size(), 10u);  // 9 sheep, the sheepdog and the world
}

// Lockstep: the same scenario gives the same trajectory, byte for byte, and the distributed run
// computes exactly what the in-process reference computes.
TEST(Runs, LockstepIsDeterministicAndMatchesTheLocalReference) {
  const std::string a = fresh_dir("determinism_a"), b = fresh_dir("determinism_b");
  const auto sa = run_scenario("corridor", 25, a, 0);
  const auto sb = run_scenario("corridor", 26, b, 0);
  const std::string ta = read_file(a + "/trajectory.csv");
  ASSERT_GT(ta.size(), 1000u);
  EXPECT_TRUE(ta == read_file(b + "/trajectory.csv")) << "trajectory.csv differs between two lockstep runs";
  EXPECT_EQ(sa["state_digest"], sb["state_digest"]) << "two lockstep runs went through different states";

  expect_matches_local_run(sa, load_scenario(source("scenarios/corridor.yaml")));
}

}  // namespace
}  // namespace herd::test
