// Failure paths with real processes: bad input (exit 2), a missing agent (exit 3), a killed
// sheep (exit 3, named, nothing left behind), a stop signal, and a sheep that sends NaN.
#include "harness.hpp"

#include "herd/dds/agent_session.hpp"
#include "herd/dds/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <limits>
#include <thread>

namespace herd::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test setup: '" + from + "' not in the base scenario");
  return text.replace(at, from.size(), to);
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* field;  // must appear in the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, EveryEntryPointExitsTwoNamingFileAndField) {
  const BadCase& c = GetParam();
  const std::string dir = fresh_dir(std::string("bad_") + c.name);
  const std::string file = dir + "/" + c.name + ".yaml";
  write_file(file, replaced(read_file(source("scenarios/open_field.yaml")), c.from, c.to));
  for (const auto& argv : std::vector<std::vector<std::string>>{
           {bin("herd"), "run", file, "--out", dir + "/run", "--domain", "40", "--no-plot"},
           {bin("herd"), "check", file},
           {bin("herd"), "plan", file},
           {bin("herd-world"), "--scenario", file, "--out", dir + "/w", "--domain", "40"}}) {
    const Result r = run(argv, 30);
    EXPECT_EQ(r.exit_code, 2) << argv[0] << " " << argv[1] << ": " << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.field), std::string::npos) << "expected field " << c.field << " in: " << r.output;
  }
  EXPECT_TRUE(find_processes({"herd-world", "40"}).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, BadInput,
    ::testing::Values(
        BadCase{"malformed", "name: open_field", "name: [open_field", "(yaml)"},
        BadCase{"unknown_field", "name: open_field", "name: open_field\ncolour: red", "colour"},
        BadCase{"missing_goal", "goal: [13.0, 13.0]", "", "goal"},
        BadCase{"off_grid", "[3.0, 4.0, 2.0, 4.0]", "[3.05, 4.0, 2.0, 4.0]", "obstacles[0]"},
        BadCase{"outside_arena", "[3.0, 4.0, 2.0, 4.0]", "[14.0, 4.0, 2.0, 4.0]", "obstacles[0]"},
        BadCase{"duplicate_id", "{id: 2, position", "{id: 1, position", "formation.sheep"},
        BadCase{"unknown_edge_target", "[4, 3]]", "[4, 7]]", "formation.edges"},
        BadCase{"not_persistent", "[4, 3]]", "[4, 3], [2, 4]]", "formation.edges"},
        BadCase{"margin_below_R_F", "margin: 0.8", "margin: 0.5", "map.margin"},
        BadCase{"goal_not_white", "goal: [13.0, 13.0]", "goal: [13.0, 14.6]", "goal"},
        BadCase{"no_path", "  - [11.0, 5.0, 1.5, 3.5]", "  - [11.0, 5.0, 1.5, 3.5]\n  - [0.0, 7.0, 15.0, 0.5]",
                "goal"},
        BadCase{"dt_zero", "dt: 0.01", "dt: 0.0", "simulation.dt"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Failures, SheepWithAnIdTheScenarioLacksExitsTwo) {
  const std::string dir = fresh_dir("sheep_9");
  const pid_t world = spawn({bin("herd-world"), "--scenario", source("scenarios/open_field.yaml"), "--out", dir,
                             "--domain", "41", "--startup-timeout", "20"},
                            dir + "/world.log");
  const Result r = run({bin("herd-sheep"), "--id", "9", "--domain", "41", "--wait", "15"}, 30);
  kill(world, SIGTERM);
  wait_for(world, 10);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no sheep 9"), std::string::npos) << r.output;
}

// The agent joins again with a new participant after 1 s; the message names the whole --wait.
TEST(Failures, SheepWithoutAWorldSaysItWaitedTheWholeWait) {
  const Result r = run({bin("herd-sheep"), "--id", "1", "--domain", "189", "--wait", "2"}, 30);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("within 2 s (no world found"), std::string::npos) << r.output;
}

TEST(Failures, WorldNamesMissingAgentsAfterStartupTimeout) {
  const std::string dir = fresh_dir("startup_timeout");
  const Result r = run({bin("herd-world"), "--scenario", source("scenarios/open_field.yaml"), "--out", dir,
                        "--domain", "42", "--startup-timeout", "2"},
                       30);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing sheepdog, sheep-1, sheep-2, sheep-3, sheep-4"), std::string::npos) << r.output;
}

// Starts `herd run` in real time (slow enough to act mid-run) and waits until ticks flow.
pid_t start_realtime_run(const std::string& dir, int domain) {
  const pid_t herd = spawn({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                            std::to_string(domain), "--mode", "realtime", "--no-plot"},
                           dir + "/herd.log");
  for (int i = 0; i < 300 && !(fs::exists(dir + "/trajectory.csv") && fs::file_size(dir + "/trajectory.csv") > 2000);
       ++i)
    std::this_thread::sleep_for(100ms);
  return herd;
}

TEST(Failures, KilledSheepMakesRunExitThreeNamingItWithNothingLeft) {
  const std::string dir = fresh_dir("kill_sheep");
  const std::string domain = "43";
  const pid_t herd = start_realtime_run(dir, 43);
  const auto victims = find_processes({"herd-sheep", "--id", "2", domain});
  ASSERT_EQ(victims.size(), 1u) << read_file(dir + "/herd.log");
  kill(victims[0], SIGKILL);
  EXPECT_EQ(wait_for(herd, 30), 3);
  EXPECT_NE(read_file(dir + "/herd.log").find("sheep-2 died"), std::string::npos) << read_file(dir + "/herd.log");
  for (const char* name : {"herd-world", "herd-sheep", "herd-sheepdog"})
    EXPECT_TRUE(find_processes({name, domain}).empty()) << name << " left behind";
  EXPECT_EQ(read_json(dir + "/summary.json")["failure"].get<std::string>().rfind("sheep-2 died", 0), 0u);
}

TEST(Failures, StopSignalEndsEveryProcess) {
  const std::string dir = fresh_dir("sigterm");
  const std::string domain = "44";
  const pid_t herd = start_realtime_run(dir, 44);
  ASSERT_EQ(find_processes({"herd-sheep", domain}).size(), 4u);
  kill(herd, SIGTERM);
  EXPECT_EQ(wait_for(herd, 30), 3);
  for (const char* name : {"herd-world", "herd-sheep", "herd-sheepdog"})
    EXPECT_TRUE(find_processes({name, domain}).empty()) << name << " left behind";
  // What the world wrote before it was stopped is all there.
  EXPECT_TRUE(read_json(dir + "/summary.json").contains("sim_time_s"));
}

// A sheep that misbehaves on purpose: this test plays sheep-4 and answers every observation
// with NaN. The world must reject each such command and count it.
TEST(Failures, NonFiniteCommandsAreRejectedAndCounted) {
  const int domain = 45;
  const std::string d = std::to_string(domain);
  const std::string dir = fresh_dir("nan_sheep");
  const std::string file = dir + "/short.yaml";
  write_file(file, replaced(read_file(source("scenarios/open_field.yaml")), "max_time: 300", "max_time: 2"));
  std::vector<pid_t> pids{
      spawn({bin("herd-world"), "--scenario", file, "--out", dir, "--domain", d}, dir + "/world.log"),
      spawn({bin("herd-sheepdog"), "--domain", d}, dir + "/sheepdog.log")};
  for (int id = 1; id <= 3; ++id)
    pids.push_back(spawn({bin("herd-sheep"), "--id", std::to_string(id), "--domain", d}, dir + "/sheep.log"));

  dds::AgentSession rogue(domain, 4);
  rogue.wait_for_scenario(20s);
  rogue.start([](const msg::Observation&, msg::Command& c) {
    msg::Vec2 v;
    v.x(std::numeric_limits<double>::quiet_NaN());
    v.y(1.0);
    c.velocity(v);
  });
  EXPECT_EQ(rogue.serve(), 0);
  EXPECT_EQ(wait_for(pids[0], 30), 1);  // max_time reached, not the goal
  for (std::size_t k = 1; k < pids.size(); ++k) wait_for(pids[k], 10);

  const auto s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["agents"]["sheep-4"]["commands_rejected"].get<std::uint64_t>(), s["ticks"].get<std::uint64_t>());
  EXPECT_EQ(s["agents"]["sheep-1"]["commands_rejected"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(s["commands_rejected"].get<std::uint64_t>(), s["ticks"].get<std::uint64_t>());
}

}  // namespace
}  // namespace herd::test
