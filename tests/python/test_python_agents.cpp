// The Python SDK in real runs: examples/python/sheep.py as sheep 4 (a follower) and as sheep 1
// (a coleader) through herd run --external, against the all-herd run; a law that raises.
#include "external_run.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace herd::test {
namespace {

const std::string kModuleDir = HERD_PYTHON_MODULE_DIR;  // empty: the module was not built

#define SKIP_WITHOUT_MODULE() \
  if (kModuleDir.empty()) GTEST_SKIP() << "the herd Python module was not built (pybind11-dev, python3-dev: scripts/install-deps.sh)"

const std::string kScenario = source("scenarios/open_field.yaml");

std::vector<std::string> python(const std::string& script) { return {HERD_PYTHON_EXE, source(script)}; }
std::vector<std::string> python_path() { return {"PYTHONPATH=" + kModuleDir}; }

class PythonAgents : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (kModuleDir.empty()) return;
    all_herd_ = fresh_dir("python-all-herd");
    const Result r = run_all_herd(kScenario, 155, all_herd_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static std::string all_herd_;

  /// sheep `id` as examples/python/sheep.py: the goal in the all-herd run's time, and the same
  /// trajectory, since the Python law does the C++ law's arithmetic operation for operation.
  static void expect_like_all_herd(int id, int domain) {
    const std::string name = "sheep-" + std::to_string(id);
    const ExternalRun r = run_external(kScenario, name, domain, python("examples/python/sheep.py"),
                                       fresh_dir("python-" + name), python_path());
    ASSERT_FALSE(r.command.empty()) << "herd run printed no command for " << name << ":\n" << r.herd.output;
    ASSERT_EQ(r.herd.exit_code, 0) << r.herd.output << "\nagent:\n" << r.agent_log;
    EXPECT_EQ(r.agent_exit, 0) << r.agent_log;
    EXPECT_NE(r.agent_log.find("(Python law)"), std::string::npos) << r.agent_log;
    const auto base = read_json(all_herd_ + "/summary.json"), ext = read_json(r.dir + "/summary.json");
    EXPECT_TRUE(ext.at("reached_goal").get<bool>());
    const double t0 = base.at("sim_time_s").get<double>(), t = ext.at("sim_time_s").get<double>();
    EXPECT_NEAR(t, t0, 0.005 * t0);
    EXPECT_EQ(read_file(r.dir + "/trajectory.csv"), read_file(all_herd_ + "/trajectory.csv"));
    EXPECT_EQ(ext.at("state_digest"), base.at("state_digest")) << "the Python law's states differ in their last bits";
    // Every tick answered by the Python agent, its round trips measured by the world.
    EXPECT_EQ(answered_ticks(r.dir, name), ext.at("ticks").get<int>() + 1);
  }
};

std::string PythonAgents::all_herd_;

TEST_F(PythonAgents, FollowerSheep4InPythonReachesTheGoalLikeAllHerd) {
  SKIP_WITHOUT_MODULE();
  expect_like_all_herd(4, 156);
}

TEST_F(PythonAgents, ColeaderSheep1InPythonReachesTheGoalLikeAllHerd) {
  SKIP_WITHOUT_MODULE();
  expect_like_all_herd(1, 157);
}

// From 64 sheep herd run makes discovery a star and prints --hub (and static endpoints) on the
// start line: the Python sheep takes that line as it is, here with the star asked for by name.
TEST(PythonFlags, ThePrintedStarLineWithHubStartsThePythonSheep) {
  SKIP_WITHOUT_MODULE();
  const ExternalRun r = run_external(kScenario, "sheep-4", 159, python("examples/python/sheep.py"),
                                     fresh_dir("python-star"), python_path(), 240.0, {"--discovery", "star"});
  ASSERT_NE(r.command.find("--hub "), std::string::npos) << r.command << "\n" << r.herd.output;
  ASSERT_EQ(r.herd.exit_code, 0) << r.herd.output << "\nagent:\n" << r.agent_log;
  EXPECT_EQ(r.agent_exit, 0) << r.agent_log;
  EXPECT_GT(answered_ticks(r.dir, "sheep-4"), 0);
}

TEST(PythonLaw, ALawThatRaisesEndsTheAgentWithExit3AndATraceback) {
  SKIP_WITHOUT_MODULE();
  const ExternalRun r = run_external(kScenario, "sheep-2", 158, python("tests/python/raising_law.py"),
                                     fresh_dir("python-raising"), python_path());
  ASSERT_FALSE(r.command.empty()) << r.herd.output;
  EXPECT_EQ(r.agent_exit, 3) << r.agent_log;
  EXPECT_NE(r.agent_log.find("ZeroDivisionError: this law fails at tick 30"), std::string::npos) << r.agent_log;
  EXPECT_NE(r.agent_log.find("the law failed at tick 30"), std::string::npos) << r.agent_log;
  // The numpy answers before it were commands like any other; none came after.
  EXPECT_EQ(answered_ticks(r.dir, "sheep-2"), 30) << r.herd.output;
}

// The world judges the outcome: a Python sheepdog that stands still and returns DONE from its
// first tick does not reach the goal; the run goes on to max_time, exit 1, every claim refused.
TEST(PythonSheepdog, AClaimOfTheGoalTheWorldDoesNotConfirmIsRefused) {
  SKIP_WITHOUT_MODULE();
  std::string text = read_file(kScenario);
  const auto at = text.find("max_time: 300");
  ASSERT_NE(at, std::string::npos) << "open_field.yaml has no 'max_time: 300' to cut";
  text.replace(at, 13, "max_time: 5");
  const std::string scenario = fresh_dir("python-liar") + ".yaml";
  std::ofstream(scenario) << text;
  const ExternalRun r = run_external(scenario, "sheepdog", 187, python("tests/python/lying_sheepdog.py"),
                                     fresh_dir("python-liar"), python_path());
  ASSERT_FALSE(r.command.empty()) << r.herd.output;
  EXPECT_EQ(r.herd.exit_code, 1) << r.herd.output << "\nagent:\n" << r.agent_log;
  EXPECT_EQ(r.agent_exit, 0) << r.agent_log;
  const auto s = read_json(r.dir + "/summary.json");
  EXPECT_FALSE(s.at("reached_goal").get<bool>()) << s.dump(2);
  EXPECT_EQ(s.at("end_reason").get<std::string>(), "max_time reached");
  EXPECT_GT(s.at("agents").at("sheepdog").at("claims_refused").get<int>(), 400) << s.at("agents").dump(2);
  EXPECT_NE(read_file(r.dir + "/events.log").find("refused the sheepdog's claim that the goal is reached at tick 0"),
            std::string::npos);
}

}  // namespace
}  // namespace herd::test
