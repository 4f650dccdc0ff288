// Sheepdog strategies through real processes: routed where the paper's sheepdog fails, the shipped
// scenarios under routed over DDS, and lockstep determinism of routed against its in-process run.
#include "harness.hpp"


#include <gtest/gtest.h>

namespace herd::test {
namespace {

nlohmann::json run_with(const std::string& scenario, const std::string& strategy, int domain, const std::string& dir,
                        int expected_exit, bool in_process = false) {
  std::vector<std::string> argv{bin("herd"), "run", source(scenario), "--strategy", strategy, "--out", dir, "--no-plot"};
  if (in_process) {
    argv.push_back("--in-process");
  } else {
    argv.insert(argv.end(), {"--domain", std::to_string(domain)});
  }
  const Result r = run(argv);
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  return read_json(dir + "/summary.json");
}

void expect_clean_goal(const nlohmann::json& s) {
  EXPECT_TRUE(s["reached_goal"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["strategy"].get<std::string>(), "routed");
  EXPECT_LE(s["max_distortion"].get<double>(), 0.05);
  EXPECT_EQ(s["contacts"].get<int>(), 0);
}

// The dog starts behind a wall: the paper's straight positioning line runs into it for good.
TEST(Strategies, RoutedGoesAroundAWallOnTheDogsStraightLineWherePaperDoesNot) {
  const std::string map = "tests/resources/strategies/blocked_line.yaml";
  const auto paper = run_with(map, "paper", 0, fresh_dir("blocked_paper"), 1, /*in_process=*/true);
  EXPECT_FALSE(paper["reached_goal"].get<bool>());
  EXPECT_GT(paper["contacts"].get<int>(), 0);  // the sheepdog pressed against the wall
  const auto routed = run_with(map, "routed", 171, fresh_dir("blocked_routed"), 0);
  expect_clean_goal(routed);
}

// The formation in a corner, its way out along the bottom wall: the paper's pbar lies outside the
// arena (it stalls); routed pushes it out of the corner from the pocket, then along the wall.
TEST(Strategies, RoutedBringsAFormationOutOfACornerAndAlongAWallWherePaperStalls) {
  const std::string map = "tests/resources/strategies/corner_wall.yaml";
  const auto paper = run_with(map, "paper", 0, fresh_dir("corner_paper"), 1, /*in_process=*/true);
  EXPECT_FALSE(paper["reached_goal"].get<bool>());
  EXPECT_EQ(paper["end_reason"].get<std::string>(), "the sheepdog stalled");
  const std::string dir = fresh_dir("corner_routed");
  const auto routed = run_with(map, "routed", 195, dir, 0);
  expect_clean_goal(routed);
  // Along the wall: c_F stays low on its way to the goal, never pushed up into the open.
  const std::string rows = read_file(dir + "/trajectory.csv");
  double highest = 0.0;
  std::size_t at = rows.find('\n') + 1;
  while (at < rows.size()) {
    const std::size_t comma = rows.find(',', rows.find(',', at) + 1);
    highest = std::max(highest, std::stod(rows.substr(comma + 1)));
    at = rows.find('\n', at) + 1;
    if (at == 0) break;
  }
  EXPECT_LT(highest, 3.0) << "c_F left the wall";
}

// A dead end that herd check accepts: the dog cannot get behind the formation, so no push moves it
// towards the goal. routed ends the run early with its own end_reason, not at max_time.
TEST(Strategies, RoutedEndsEarlyWhenTheFormationCannotBePushedOn) {
  const std::string dir = fresh_dir("dead_end_routed");
  const auto s = run_with("tests/resources/strategies/dead_end.yaml", "routed", 196, dir, 1);
  EXPECT_FALSE(s["reached_goal"].get<bool>());
  EXPECT_EQ(s["end_reason"].get<std::string>(), "the formation cannot be pushed on");
  EXPECT_LT(s["sim_time_s"].get<double>(), 20.0);  // max_time is 120 s
  EXPECT_NE(read_file(dir + "/events.log").find("phase blocked"), std::string::npos);  // as the world heard it
}

TEST(Strategies, RoutedRunsTheShippedScenariosOverDds) {
  for (const char* name : {"open_field", "leader_follower"}) {
    const auto s = run_with(std::string("scenarios/") + name + ".yaml", "routed", 172, fresh_dir(std::string("routed_") + name), 0);
    expect_clean_goal(s);
  }
}

// Lockstep: two routed runs give the same bytes, and the distributed run computes what the
// in-process reference computes with the same strategy.
TEST(Strategies, RoutedLockstepIsDeterministicAndMatchesTheLocalReference) {
  const std::string a = fresh_dir("routed_det_a"), b = fresh_dir("routed_det_b");
  const auto sa = run_with("scenarios/corridor.yaml", "routed", 173, a, 0);
  run_with("scenarios/corridor.yaml", "routed", 174, b, 0);
  const std::string ta = read_file(a + "/trajectory.csv");
  ASSERT_GT(ta.size(), 1000u);
  EXPECT_TRUE(ta == read_file(b + "/trajectory.csv")) << "trajectory.csv differs between two routed lockstep runs";
  EXPECT_EQ(read_json(a + "/summary.json")["state_digest"], read_json(b + "/summary.json")["state_digest"]);
  expect_clean_goal(sa);

  ScenarioDef def = load_scenario_file(source("scenarios/corridor.yaml"));
  def.dog_strategy = "routed";
  expect_matches_local_run(sa, build_scenario(def));
}

}  // namespace
}  // namespace herd::test
