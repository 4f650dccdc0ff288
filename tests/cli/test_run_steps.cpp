// herd run's steps without DDS traffic: its choices, the children's argv and environment, what it
// takes from the world's announcements, what an ended child means, and validation's refusals.
#include "run_steps.hpp"

#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace herd::cli {
namespace {

namespace fs = std::filesystem;

const std::string kOpenField = std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("herd_cli_tests-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ChooseTransport, AutoTakesSharedMemoryForASmallRunWithoutAPlan) {
  EXPECT_EQ(choose_transport("", "", 4, false).value, "shm");
  EXPECT_EQ(choose_transport("", "", kLargeFormationSheep, false).value, "udp");
  const Choice lossy = choose_transport("", "", 4, true);
  EXPECT_EQ(lossy.value, "udp");
  EXPECT_NE(lossy.why.find("fault plan"), std::string::npos) << lossy.why;
}

TEST(ChooseTransport, AFlagOrTheEnvironmentWinsButAPlanForcesUdp) {
  EXPECT_EQ(choose_transport("udp", "shm", 4, false).value, "udp");
  EXPECT_EQ(choose_transport("", "udp", 4, false).value, "udp");
  EXPECT_EQ(choose_transport("shm", "", 40, false).value, "shm");
  EXPECT_EQ(choose_transport("shm", "", 4, true).value, "udp");
}

TEST(ChooseQos, FlagThenEnvironmentThenSize) {
  EXPECT_EQ(choose_qos("best_effort", "reliable", 4, false).value, "best_effort");
  EXPECT_EQ(choose_qos("", "best_effort", 40, false).value, "best_effort");
  EXPECT_EQ(choose_qos("", "", 40, false).value, "reliable_large");
  EXPECT_EQ(choose_qos("", "", 40, true).value, "reliable");
  EXPECT_EQ(choose_qos("", "", 4, false).value, "reliable");
}

TEST(ChooseDiscovery, AutoBySizeExceptSecureOrSharedMemory) {
  EXPECT_EQ(choose_discovery("auto", 40, false, false, false).value, "server");
  EXPECT_EQ(choose_discovery("auto", 4, false, false, false).value, "simple");
  EXPECT_EQ(choose_discovery("auto", 40, true, false, false).value, "simple");
  EXPECT_EQ(choose_discovery("auto", 40, false, true, false).value, "simple");
  EXPECT_EQ(choose_discovery("auto", 4, false, false, true).value, "external");
  EXPECT_EQ(choose_discovery("server", 4, false, false, false).value, "server");
  EXPECT_EQ(choose_discovery("auto", 64, false, false, false).value, "star");
  EXPECT_EQ(choose_discovery("auto", 100, false, false, false).value, "star");
  EXPECT_EQ(choose_discovery("auto", 63, false, false, false).value, "server");
  EXPECT_EQ(choose_discovery("auto", 100, true, false, false).value, "simple");
  EXPECT_EQ(choose_discovery("auto", 100, false, false, true).value, "external");
  EXPECT_EQ(choose_discovery("star", 4, false, false, false).value, "star");
}

TEST(ChildEnvironment, SetsReplacesAndRemovesOnlyWhatItIsTold) {
  const std::vector<std::string> base{"PATH=/bin", "ROS_DISCOVERY_SERVER=10.0.0.1:1", "HOME=/root"};
  const auto env = child_environment(base, {{"ROS_DISCOVERY_SERVER", std::nullopt}, {"FASTDDS_STATISTICS", "X"}});
  EXPECT_EQ(env, (std::vector<std::string>{"PATH=/bin", "HOME=/root", "FASTDDS_STATISTICS=X"}));
  const auto server = child_environment(base, {{"ROS_DISCOVERY_SERVER", "127.0.0.1:2"}});
  EXPECT_EQ(server, (std::vector<std::string>{"PATH=/bin", "HOME=/root", "ROS_DISCOVERY_SERVER=127.0.0.1:2"}));
}

bool has_pair(const std::vector<std::string>& argv, const std::string& flag, const std::string& value) {
  for (std::size_t k = 0; k + 1 < argv.size(); ++k)
    if (argv[k] == flag && argv[k + 1] == value) return true;
  return false;
}

TEST(BuildChildren, EveryChildGetsTheSharedFlagsItsOwnEnvironmentAndTheScenarioCopy) {
  RunOptions o;
  o.scenario = kOpenField;
  o.out_dir = scratch("children").string();
  const ValidRun v = validate(o, RunEnvironment{});
  Acquired a;
  a.run_id = "r1";
  a.scenario_file = (v.dir / "scenario.yaml").string();
  const ChildSetup setup{shared_args(v, a, "reliable"), {"A=1", "ROS_DISCOVERY_SERVER=127.0.0.1:9"}, "/opt/herd/bin"};
  const char* own_before = std::getenv("ROS_DISCOVERY_SERVER");
  const std::vector<Child> children = build_children(v, a, setup);
  ASSERT_EQ(children.size(), v.scenario.formation.ids.size() + 2);
  EXPECT_EQ(children[0].name, "world");
  EXPECT_TRUE(has_pair(children[0].argv, "--scenario", a.scenario_file));
  EXPECT_EQ(children[1].name, "sheepdog");
  EXPECT_EQ(children[2].name, "sheep-" + std::to_string(v.scenario.formation.ids[0]));
  for (const Child& c : children) {
    EXPECT_EQ(c.env, setup.env) << c.name;
    EXPECT_TRUE(has_pair(c.argv, "--run-id", "r1")) << c.name;
    EXPECT_TRUE(has_pair(c.argv, "--transport", v.transport.value)) << c.name;
  }
  EXPECT_EQ(std::getenv("ROS_DISCOVERY_SERVER"), own_before);  // herd's own environment untouched
}

TEST(ChooseTransport, AutoTakesUdpWhenAnAgentIsExternalButAFlagStays) {
  RunOptions o;
  o.external = {"sheep-4"};
  const Choice c = choose_transport("", "", 4, false, udp_needed_by(o));
  EXPECT_EQ(c.value, "udp");
  EXPECT_NE(c.why.find("--external"), std::string::npos) << c.why;
  EXPECT_EQ(choose_transport("shm", "", 4, false, udp_needed_by(o)).value, "shm");
}

// The hub and the discovery server listen on UDP: asking for either must not meet shared memory.
TEST(ChooseTransport, AutoTakesUdpWhenTheDiscoveryAskedForListensOnUdp) {
  for (const char* mode : {"star", "server"}) {
    RunOptions o;
    o.discovery = mode;
    const Choice c = choose_transport("", "", 4, false, udp_needed_by(o));
    EXPECT_EQ(c.value, "udp") << mode;
    EXPECT_NE(c.why.find(std::string("--discovery ") + mode), std::string::npos) << c.why;
  }
  RunOptions plain;
  EXPECT_EQ(udp_needed_by(plain), "") << "auto discovery must leave shared memory to the size rule";
}

TEST(External, TheNamedAgentsAreLeftOutAndPrintedWithTheRunsFlags) {
  RunOptions o;
  o.scenario = kOpenField;
  o.out_dir = scratch("external").string();
  o.external = {"sheep-4", "sheepdog"};
  const ValidRun v = validate(o, RunEnvironment{});
  EXPECT_EQ(v.transport.value, "udp");
  Acquired a;
  a.run_id = "r1";
  const ChildSetup setup{shared_args(v, a, "reliable"), {"A=1", "ROS_DISCOVERY_SERVER=127.0.0.1:9"}, "/opt/herd bin"};
  const std::vector<Child> children = build_children(v, a, setup);
  EXPECT_EQ(children.size(), v.scenario.formation.ids.size());  // the world and 3 of 4 sheep
  for (const Child& c : children) EXPECT_TRUE(c.name != "sheep-4" && c.name != "sheepdog") << c.name;
  const std::vector<Child> external = external_agents(v, a, setup);
  ASSERT_EQ(external.size(), 2u);
  EXPECT_EQ(external[0].name, "sheepdog");
  EXPECT_EQ(external[1].name, "sheep-4");
  const std::string line = shell_command(external[1], {"ROS_DISCOVERY_SERVER", "A", "NOT_SET_HERE"});
  EXPECT_EQ(line.rfind("ROS_DISCOVERY_SERVER=127.0.0.1:9 A=1 '/opt/herd bin/herd-sheep' --id 4 ", 0), 0u) << line;
  EXPECT_NE(line.find("--run-id r1"), std::string::npos) << line;
  EXPECT_NE(line.find("--transport udp"), std::string::npos) << line;
}

TEST(External, UnknownRepeatedOrFaultedNamesAreRefusedNamingTheFlag) {
  RunOptions o;
  o.scenario = kOpenField;
  o.out_dir = scratch("external_bad").string();
  for (const std::vector<std::string>& names : std::vector<std::vector<std::string>>{
           {"sheep-9"}, {"world"}, {"sheep-2", "sheep-2"}}) {
    o.external = names;
    try {
      validate(o, RunEnvironment{});
      ADD_FAILURE() << names[0] << " was accepted";
    } catch (const RunError& e) {
      EXPECT_EQ(e.code(), kExitBadInput);
      EXPECT_NE(std::string(e.what()).find("--external"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("known: sheepdog, sheep-1, sheep-2, sheep-3, sheep-4"), std::string::npos)
          << e.what();
    }
  }
  const fs::path plan = scratch("external_plan") / "plan.yaml";
  std::ofstream(plan) << "faults:\n  crashes:\n    - {process: sheep-2, at: 1.0}\n";
  o.faults = plan.string();
  o.external = {"sheep-2"};
  try {
    validate(o, RunEnvironment{});
    ADD_FAILURE() << "a crash of an external agent was accepted";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("crashes it"), std::string::npos) << e.what();
  }
}

msg::RunControl control(const std::string& run_id, msg::RunState state, const std::string& reason = "",
                        int exit_code = 0) {
  msg::RunControl c;
  c.run_id(run_id);
  c.state(state);
  c.reason(reason);
  c.exit_code(exit_code);
  return c;
}

TEST(RunAnnouncements, TicksFromRunTickingOnAndEndsAtRunEndedOfItsOwnRunOnly) {
  RunAnnouncements world("run-a");
  world.heard(control("run-a", msg::RUN_WAITING));
  EXPECT_FALSE(world.ticking());
  world.heard(control("run-b", msg::RUN_TICKING));  // another run's durable sample
  world.heard(control("run-b", msg::RUN_ENDED, "goal reached", 0));
  EXPECT_FALSE(world.ticking());
  EXPECT_FALSE(world.ended());
  world.heard(control("run-a", msg::RUN_TICKING));
  EXPECT_TRUE(world.ticking());
  world.heard(control("run-a", msg::RUN_ENDED, "max_time reached", 1));
  EXPECT_TRUE(world.ticking());  // the base of the cost per tick stays
  ASSERT_TRUE(world.ended());
  EXPECT_EQ(world.ended()->reason, "max_time reached");
  EXPECT_EQ(world.ended()->exit_code, 1);
}

Child ended(const std::string& name, int status) {
  Child c;
  c.name = name;
  c.status = status;
  return c;
}

TEST(JudgeExit, TheWorldEndsTheRunAnAgentFailsItUnlessPlannedOrClean) {
  const Verdict world = judge_exit(ended("world", 1 << 8), false, false);
  EXPECT_TRUE(world.world_done);
  EXPECT_EQ(world.code, 1);
  EXPECT_TRUE(world.failure.empty());
  const Verdict killed = judge_exit(ended("world", SIGKILL), false, false);
  EXPECT_EQ(killed.code, kExitRuntime);
  EXPECT_NE(killed.failure.find("the world died"), std::string::npos);
  EXPECT_FALSE(judge_exit(ended("world", SIGKILL), true, true).world_done);
  EXPECT_NE(judge_exit(ended("sheep-2", SIGKILL), false, false).failure.find("sheep-2 died"), std::string::npos);
  EXPECT_TRUE(judge_exit(ended("sheep-2", SIGKILL), true, true).failure.empty());
  EXPECT_TRUE(judge_exit(ended("sheep-2", 0), false, false).failure.empty());
}

TEST(JudgeExit, AWorldThatDiesAfterAnnouncingItsEndSaysWhatItAnnounced) {
  const Verdict v = judge_exit(ended("world", SIGABRT), false, false, AnnouncedEnd{"goal reached", 0});
  EXPECT_TRUE(v.world_done);
  EXPECT_EQ(v.code, kExitRuntime);
  EXPECT_NE(v.failure.find("the world died after it announced its end (goal reached, exit status 0)"),
            std::string::npos)
      << v.failure;
  EXPECT_EQ(judge_exit(ended("world", 1 << 8), false, false, AnnouncedEnd{"max_time reached", 1}).code, 1);
}

// After the world's end announcement the run's outputs are written: an agent that dies leaving is
// noted, not a failure; before it, the same death fails the run.
TEST(JudgeExit, AnAgentThatDiesAfterTheAnnouncedEndIsNotedNotAFailure) {
  const Verdict after = judge_exit(ended("sheep-11", SIGABRT), false, false, AnnouncedEnd{"goal reached", 0});
  EXPECT_TRUE(after.failure.empty()) << after.failure;
  EXPECT_NE(after.after_end.find("sheep-11"), std::string::npos) << after.after_end;
  const Verdict before = judge_exit(ended("sheep-11", SIGABRT), false, false);
  EXPECT_NE(before.failure.find("sheep-11 died"), std::string::npos) << before.failure;
  EXPECT_TRUE(before.after_end.empty());
  EXPECT_TRUE(judge_exit(ended("sheep-11", 0), false, false, AnnouncedEnd{"goal reached", 0}).after_end.empty());
}

// An agent that ends before the world announced the end, even with status 0, is reported; the
// world goes on without it. After the announcement status 0 is an agent that saw the end.
TEST(JudgeExit, AnAgentThatEndsBeforeTheAnnouncedEndIsReportedWhateverItsStatus) {
  const Verdict clean = judge_exit(ended("sheep-2", 0), false, false);
  EXPECT_EQ(clean.ended_early, "sheep-2: exit status 0");
  EXPECT_TRUE(clean.failure.empty()) << clean.failure;
  const Verdict killed = judge_exit(ended("sheep-2", SIGKILL), false, false);
  EXPECT_NE(killed.ended_early.find("sheep-2: killed by signal 9"), std::string::npos) << killed.ended_early;
  EXPECT_NE(killed.failure.find("sheep-2 died"), std::string::npos);
  EXPECT_TRUE(judge_exit(ended("sheep-2", 0), false, false, AnnouncedEnd{"goal reached", 0}).ended_early.empty());
  EXPECT_TRUE(judge_exit(ended("sheep-2", SIGKILL), true, true).ended_early.empty());  // the fault plan's
}

// The world exits with the status it announced; when it does not, the run says so and fails.
TEST(JudgeExit, AWorldThatExitsWithAnotherStatusThanItAnnouncedFailsTheRun) {
  const Verdict v = judge_exit(ended("world", 3 << 8), false, false, AnnouncedEnd{"goal reached", 0});
  EXPECT_TRUE(v.world_done);
  EXPECT_NE(v.failure.find("announced its end with exit status 0 (goal reached) but exited with 3"), std::string::npos)
      << v.failure;
  EXPECT_TRUE(judge_exit(ended("world", 3 << 8), false, false, AnnouncedEnd{"an output could not be written", 3})
                  .failure.empty());
}

// A child reaped behind the supervisor's back has no status to give: the world's end is a failure
// that says so, never a wait without end or a status 0 made up.
TEST(JudgeExit, AWorldWhoseStatusIsUnknownFailsTheRunSayingWhy) {
  Child world = ended("world", kStatusUnknown);
  world.wait_error = "its exit status is unknown: wait4(12) failed: No child processes (reaped elsewhere)";
  const Verdict v = judge_exit(world, false, false);
  EXPECT_TRUE(v.world_done);
  EXPECT_EQ(v.code, kExitRuntime);
  EXPECT_NE(v.failure.find("reaped elsewhere"), std::string::npos) << v.failure;
}

TEST(Validate, RefusesContradictoryFlagsWithExitTwo) {
  RunOptions o;
  o.scenario = kOpenField;
  o.secure = true;
  o.statistics = true;
  try {
    validate(o, RunEnvironment{});
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_EQ(e.code(), kExitBadInput);
    EXPECT_NE(std::string(e.what()).find("--statistics"), std::string::npos) << e.what();
  }
  o = RunOptions{};
  o.scenario = "/nonexistent/scenario.yaml";
  EXPECT_THROW(validate(o, RunEnvironment{}), RunError);
  o.scenario = kOpenField;
  RunEnvironment bad_transport;
  bad_transport.transport = "tcp";
  EXPECT_THROW(validate(o, bad_transport), RunError);  // never a silent default
}

}  // namespace
}  // namespace herd::cli

namespace herd::cli {
namespace {

TEST(CompleteSummary, AddsEveryProcessAndTheCostPerTickToTheWorldsSummary) {
  const fs::path dir = scratch("summary_ok");
  std::ofstream(dir / "summary.json") << R"({"scenario": "s", "ticks": 100, "end_reason": "goal reached"})";
  Supervisor sup;
  sup.start({"sheep-1", {"/bin/sh", "-c", "exit 0"}, "", {}});
  ASSERT_TRUE(sup.wait_all(5000));
  Outcome out;
  out.code = 0;
  out.at_tick_start = Supervisor::Usage{0.0, 0};
  const nlohmann::json s = complete_summary(dir, sup, out);
  EXPECT_EQ(s["end_reason"], "goal reached");
  EXPECT_TRUE(s["processes"].contains("sheep-1"));
  EXPECT_TRUE(s["processes"].contains("herd"));
  EXPECT_TRUE(s.contains("cpu_per_tick_ms"));
  EXPECT_FALSE(s.contains("failure"));
  EXPECT_EQ(read_summary_file(dir), s);  // what it returns is what it wrote
}

TEST(CompleteSummary, AnAgentThatEndedEarlyIsInSummaryJsonAndEventsLog) {
  const fs::path dir = scratch("summary_ended_early");
  std::ofstream(dir / "summary.json") << R"({"scenario": "s", "ticks": 100, "sim_time_s": 2.0, "end_reason": "goal reached"})";
  std::ofstream(dir / "events.log") << "t=0.00 startup\n";
  Outcome out;
  out.code = 0;
  out.ended_early = {"sheep-2: exit status 0"};
  const nlohmann::json s = complete_summary(dir, Supervisor{}, out);
  EXPECT_EQ(s["ended_early"], nlohmann::json::array({"sheep-2: exit status 0"}));
  std::stringstream events;
  events << std::ifstream(dir / "events.log").rdbuf();
  EXPECT_EQ(events.str(), "t=0.00 startup\nt=2.00 herd run: sheep-2: exit status 0, before the world announced the "
                          "end of the run (summary.json ended_early)\n");
}

TEST(CompleteSummary, AFailureWithoutAWorldSummarySaysWhyAndExitThree) {
  const fs::path dir = scratch("summary_failed");
  Outcome out;
  out.failure = "herd run failed: something";
  const nlohmann::json s = complete_summary(dir, Supervisor{}, out);
  EXPECT_EQ(s["end_reason"], out.failure);
  EXPECT_EQ(s["exit_code"], kExitRuntime);
  EXPECT_EQ(s["reached_goal"], false);
  EXPECT_EQ(read_summary_file(dir)["failure"], out.failure);
}

TEST(CompleteSummary, AFailedWriteIsAWriteErrorNamingTheFile) {
  const fs::path dir = scratch("summary_unwritable") / "missing";
  try {
    complete_summary(dir, Supervisor{}, Outcome{});
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "summary.json").string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace herd::cli

#include "in_process.hpp"

namespace herd::cli {
namespace {

// The plot gets the run directory as one argument: a quote, a space or a ';' in it means nothing.
TEST(DrawPlot, TakesARunDirectoryWithAQuoteAndASpaceAsOneArgument) {
  if (!fs::exists("/usr/bin/python3") || std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const fs::path dir = scratch("plot") / "it's a run; touch x";
  const nlohmann::json s = run_in_process(load_scenario(kOpenField), dir);
  ASSERT_EQ(s.value("exit_code", -1), 0) << s.dump();
  draw_plot(dir);
  EXPECT_TRUE(fs::exists(dir / "trajectory.png"));
  EXPECT_FALSE(fs::exists(dir.parent_path() / "x"));
  EXPECT_FALSE(fs::exists("x"));
}

}  // namespace
}  // namespace herd::cli
