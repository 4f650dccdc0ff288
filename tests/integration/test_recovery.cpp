// World recovery with real processes: a world killed mid-run and resumed from its checkpoint
// writes the trajectory of an uninterrupted run, byte for byte; a fault plan crashes and restarts
// the world by itself; a killed world's run still gets its summary (failure named) and plot; a
// bad checkpoint is refused with one message. Domains 190-197.
#include "harness.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

namespace herd::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// trajectory.csv of the in-process reference (herd::run_local), which writes the bytes of an
/// uninterrupted lockstep run (tests/integration/test_runs.cpp checks that).
std::string reference_trajectory(const std::string& scenario, const std::string& dir) {
  const Result r = run({bin("herd"), "run", source("scenarios/" + scenario + ".yaml"), "--in-process", "--out", dir,
                        "--no-plot"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_file(dir + "/trajectory.csv");
}

/// The tick of the checkpoint in `dir`, or 0 while there is none.
std::uint64_t checkpoint_tick(const std::string& dir) {
  try {
    if (fs::exists(dir + "/checkpoint.json")) return read_json(dir + "/checkpoint.json").value("tick", 0ull);
  } catch (const std::exception&) {
  }
  return 0;
}

/// Every (tick, agent) of latency.csv must be there once: none lost, none doubled by the resume.
void expect_latency_rows_once(const std::string& file, std::uint64_t ticks, std::size_t agents) {
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  std::map<std::uint64_t, std::set<std::string>> seen;
  std::size_t doubled = 0;
  while (std::getline(in, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    const std::uint64_t tick = std::stoull(line.substr(0, c1));
    if (!seen[tick].insert(line.substr(c1 + 1, c2 - c1 - 1)).second) ++doubled;
  }
  EXPECT_EQ(doubled, 0u) << "rows doubled in " << file;
  std::size_t short_ticks = 0;
  for (std::uint64_t t = 0; t < ticks; ++t) short_ticks += seen[t].size() == agents ? 0 : 1;
  EXPECT_EQ(short_ticks, 0u) << "ticks without a row for every agent in " << file;
}

struct Case {
  std::string scenario;
  int domain;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << " on domain " << c.domain; }

class WorldKilled : public ::testing::TestWithParam<Case> {};

// SIGKILL the world once its checkpoint of t = 20 s is on disk, then herd run --resume.
TEST_P(WorldKilled, ResumedRunWritesTheUninterruptedTrajectory) {
  const Case c = GetParam();
  const std::string dir = fresh_dir("recovery_" + c.scenario);
  const std::string ref = reference_trajectory(c.scenario, dir + "/reference");
  ASSERT_GT(ref.size(), 1000u);
  const std::string run_dir = dir + "/run", d = std::to_string(c.domain);
  std::vector<std::string> argv{bin("herd"), "run", source("scenarios/" + c.scenario + ".yaml"), "--out", run_dir,
                                "--domain", d};
  if (c.scenario != "open_field") argv.push_back("--no-plot");  // one plot of a failed run is enough
  const pid_t herd = spawn(argv, dir + "/first.log");
  for (int i = 0; i < 3000 && checkpoint_tick(run_dir) < 2000; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GE(checkpoint_tick(run_dir), 2000u) << read_file(dir + "/first.log");
  const auto world = find_processes({"herd-world", d});
  ASSERT_EQ(world.size(), 1u);
  kill(world[0], SIGKILL);
  // An unplanned death of the world stays a runtime failure ...
  EXPECT_EQ(wait_for(herd, 60), 3) << read_file(dir + "/first.log");
  // ... whose summary and plot are still written, from what the world had written.
  const auto failed = read_json(run_dir + "/summary.json");
  EXPECT_EQ(failed.value("failure", "").rfind("the world died", 0), 0u) << failed.dump(2);
  EXPECT_FALSE(failed.value("reached_goal", true));
  EXPECT_GE(failed.value("sim_time_s", 0.0), 19.99 - 1e-9) << failed.dump(2);  // the rows before the checkpoint
  EXPECT_EQ(failed["at_last_checkpoint"].value("tick", 0ull), checkpoint_tick(run_dir)) << failed.dump(2);
  if (c.scenario == "open_field") {
    EXPECT_GT(fs::file_size(run_dir + "/trajectory.png"), 10000u);
  }

  const std::uint64_t resumed_at = checkpoint_tick(run_dir);
  const Result r = run({bin("herd"), "run", "--resume", run_dir, "--domain", d, "--no-plot"}, 120);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(read_file(run_dir + "/trajectory.csv") == ref) << "the resumed trajectory.csv differs from the "
                                                                "uninterrupted run's";
  EXPECT_EQ(read_json(run_dir + "/summary.json")["state_digest"], read_json(dir + "/reference/summary.json")["state_digest"])
      << "the resumed run went through other states than the uninterrupted one";
  const auto s = read_json(run_dir + "/summary.json");
  EXPECT_TRUE(s.value("reached_goal", false)) << s.dump(2);
  EXPECT_EQ(s.value("resumes", 0), 1);
  EXPECT_FALSE(s.contains("failure"));
  const std::string events = read_file(run_dir + "/events.log");
  EXPECT_NE(events.find("resume: a new world goes on from the checkpoint of tick " + std::to_string(resumed_at)),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("end: goal reached"), std::string::npos);
  expect_latency_rows_once(run_dir + "/latency.csv", s["ticks"].get<std::uint64_t>(), 5);
  for (const char* name : {"herd-world", "herd-sheep", "herd-sheepdog"})
    EXPECT_TRUE(find_processes({name, d}).empty()) << name << " left behind";
}

INSTANTIATE_TEST_SUITE_P(Recovery, WorldKilled,
                         ::testing::Values(Case{"open_field", 190}, Case{"corridor", 191}),
                         [](const auto& info) { return info.param.scenario; });

// herd run crashes the world at t = 20 s and, restart_after s of wall time later, starts it again
// from its checkpoint: the run reaches the goal with the trajectory it has without the crash.
// After 2 s the agents are still waiting for the world and carry on with the new one; after 8 s
// they have given up on it (5 s) and herd run starts them again.
struct PlanCase {
  double restart_after;
  int domain;
  bool agents_restarted;
};
void PrintTo(const PlanCase& c, std::ostream* os) { *os << "restart_after " << c.restart_after; }

class WorldCrashInPlan : public ::testing::TestWithParam<PlanCase> {};

TEST_P(WorldCrashInPlan, TheRunGoesOnWithTheSameTrajectory) {
  const PlanCase c = GetParam();
  const std::string dir = fresh_dir("recovery_plan_" + std::to_string(c.domain));
  const std::string ref = reference_trajectory("open_field", dir + "/reference");
  write_file(dir + "/crash.yaml", "faults:\n  crashes:\n    - {process: world, at: 20.0, restart_after: " +
                                      std::to_string(c.restart_after) + "}\n");
  const std::string d = std::to_string(c.domain);
  const auto start = std::chrono::steady_clock::now();
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir + "/run", "--domain", d,
                        "--faults", dir + "/crash.yaml", "--no-plot"},
                       120);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the world ended as the fault plan says"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("gave up on the world while it was down") != std::string::npos, c.agents_restarted)
      << r.output;
  EXPECT_GE(wall_s, c.restart_after);  // the world was down that long
  EXPECT_TRUE(read_file(dir + "/run/trajectory.csv") == ref) << "the trajectory changed with the world's crash";
  EXPECT_EQ(read_json(dir + "/run/summary.json")["state_digest"], read_json(dir + "/reference/summary.json")["state_digest"])
      << "the states changed with the world's crash";
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s.value("reached_goal", false));
  EXPECT_EQ(s.value("resumes", 0), 1);
  bool window = false;
  for (const auto& w : s["fault_windows"]) window = window || (w["process"] == "world" && w["kind"] == "crash");
  EXPECT_TRUE(window) << s["fault_windows"].dump();
  const std::string events = read_file(dir + "/run/events.log");
  const auto gap = events.find("resume: a new world goes on from the checkpoint of tick 2000");
  EXPECT_NE(gap, std::string::npos) << events;
  EXPECT_NE(events.find("all agents present again", gap), std::string::npos) << events;
  for (const char* name : {"herd-world", "herd-sheep", "herd-sheepdog"})
    EXPECT_TRUE(find_processes({name, d}).empty()) << name << " left behind";
}

INSTANTIATE_TEST_SUITE_P(Recovery, WorldCrashInPlan,
                         ::testing::Values(PlanCase{2.0, 192, false}, PlanCase{8.0, 194, true}),
                         [](const auto& info) { return info.param.agents_restarted ? "agents_restarted" : "agents_wait"; });

// A checkpoint cut short, or none at all: exit 2 with one message naming the file, before any
// process starts.
TEST(Recovery, BadCheckpointExitsTwoNamingTheFile) {
  const std::string dir = fresh_dir("recovery_bad");
  fs::copy_file(source("scenarios/open_field.yaml"), dir + "/scenario.yaml");
  Result r = run({bin("herd"), "run", "--resume", dir, "--domain", "193"}, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/checkpoint.json: (file): missing"), std::string::npos) << r.output;
  write_file(dir + "/checkpoint.json", "{\"format\": \"herd world checkpoint\", \"version\": 1, \"tick\": 12");
  r = run({bin("herd"), "run", "--resume", dir, "--domain", "193"}, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/checkpoint.json: (json): not valid JSON: the file is torn"), std::string::npos)
      << r.output;
  r = run({bin("herd-world"), "--scenario", source("scenarios/open_field.yaml"), "--out", dir, "--resume", "--domain",
           "193"},
          30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.json: (json)"), std::string::npos) << r.output;
  EXPECT_TRUE(find_processes({"herd-world", "193"}).empty());
}

}  // namespace
}  // namespace herd::test
