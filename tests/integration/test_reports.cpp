// What a run reports is what happened, through real processes over DDS: the end the world
// announces is the status it exits with, even when its summary.json cannot be written; an agent
// that ends before the end (status 0 too) is reported by herd run and counted as lost by the
// world; a scenario name that would mean something to a shell is refused before anything runs.
#include "harness.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <thread>

namespace herd::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// summary.json cannot be written (a directory stands where it goes): the world's last write fails
// after everything else. It must announce that failure, and exit with it, not announce the goal
// and then exit 3.
TEST(Reports, AWorldWhoseSummaryCannotBeWrittenAnnouncesTheStatusItExitsWith) {
  const std::string dir = fresh_dir("report_summary_unwritable");
  fs::create_directories(dir + "/summary.json/in-the-way");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain", "146",
                        "--no-plot"});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r.output, "the world announced the end of the run: an output could not be written")) << r.output;
  EXPECT_TRUE(has(r.output, "(exit status 3)")) << r.output;
  EXPECT_FALSE(has(r.output, "but exited with")) << r.output;
  // Every agent heard that end, not "goal reached".
  for (const char* agent : {"sheepdog", "sheep-1", "sheep-4"}) {
    const std::string log = read_file(dir + "/logs/" + agent + ".log");
    EXPECT_TRUE(has(log, "the world ended the run: an output could not be written")) << agent << ":\n" << log;
  }
}

// A sheep stopped mid-run by SIGTERM exits 0, as an agent that saw the end would: it is still an
// agent that left before the end, and the run's outputs say so.
TEST(Reports, AnAgentThatExitsZeroMidRunIsReportedAndCountedAsLost) {
  const std::string dir = fresh_dir("report_ended_early");
  std::string text = read_file(source("scenarios/open_field.yaml"));
  text.replace(text.find("max_time: 300, mode: lockstep"), 29, "max_time: 12, mode: realtime");
  write_file(dir + "/scenario.yaml", text);
  const pid_t herd = spawn({bin("herd"), "run", dir + "/scenario.yaml", "--out", dir + "/run", "--domain", "147",
                            "--no-plot"},
                           dir + "/herd.log");
  const std::string trajectory = dir + "/run/trajectory.csv";
  for (int i = 0; i < 300 && !(fs::exists(trajectory) && fs::file_size(trajectory) > 2000); ++i)
    std::this_thread::sleep_for(100ms);
  const auto victims = find_processes({"herd-sheep", "--id", "2", "147"});
  ASSERT_EQ(victims.size(), 1u) << read_file(dir + "/herd.log");
  kill(victims[0], SIGTERM);
  const int code = wait_for(herd, 60);
  const std::string out = read_file(dir + "/herd.log");
  const nlohmann::json s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(code, s.value("exit_code", -1)) << out;
  EXPECT_NE(code, 3) << "not a failure: the world went on without it\n" << out;
  EXPECT_EQ(s.value("ended_early", nlohmann::json::array()), nlohmann::json::array({"sheep-2: exit status 0"})) << out;
  EXPECT_EQ(s["processes"]["sheep-2"].value("ended", ""), "exit status 0");
  const std::string events = read_file(dir + "/run/events.log");
  EXPECT_TRUE(has(events, "agent lost: sheep-2")) << events;  // the world stopped waiting for it
  EXPECT_FALSE(has(events, "agent back: sheep-2")) << events;  // and took no command it wrote before
  EXPECT_TRUE(has(events, "herd run: sheep-2: exit status 0, before the world announced the end")) << events;
  EXPECT_TRUE(has(out, "sheep-2: exit status 0 before the world announced the end of the run")) << out;
  EXPECT_TRUE(has(out, "ended early       sheep-2: exit status 0")) << out;
  EXPECT_TRUE(has(out, "; an agent ended before the end ==")) << out;
}

// The scenario's name becomes the run directory's; one that a shell would read as two commands
// is refused as bad input, naming the file and the field, and nothing runs.
TEST(Reports, AScenarioNameWithShellCharactersIsRefusedAndNothingRuns) {
  const std::string dir = fresh_dir("report_bad_name");
  std::string text = read_file(source("scenarios/open_field.yaml"));
  text.replace(0, text.find('\n'), "name: \"a'b;touch x\"");
  const std::string file = dir + "/scenario.yaml";
  write_file(file, text);
  // From inside `dir`: a `touch x` that ran would leave dir/x.
  const Result r = run({"/bin/sh", "-c", "cd \"$0\" && exec \"$1\" run \"$2\" --in-process", dir, bin("herd"), file});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, file + ": name: ")) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/x"));
  EXPECT_FALSE(fs::exists(dir + "/runs"));
  const Result check = run({bin("herd"), "check", file});
  EXPECT_EQ(check.exit_code, 2) << check.output;
  EXPECT_TRUE(has(check.output, file + ": name: ")) << check.output;
}

}  // namespace
}  // namespace herd::test
