// herd run --external: an agent left to the user, started from the command herd run prints,
// joins the run like herd's own; one that never comes is a startup timeout naming it; an agent
// given only its id and domain finds the one run there, and refuses to guess between several.
#include "harness.hpp"

#include "herd/dds/node.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace herd::test {
namespace {

/// herd run of open_field in the background, its output to DIR.log.
pid_t start_run(const std::string& dir, int domain, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir,
                                "--domain", std::to_string(domain), "--no-plot"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  // An earlier run's log would show an earlier run's command (and run id).
  std::filesystem::remove(dir + ".log");
  return spawn(argv, dir + ".log");
}

/// The command herd run printed for `name` ("external NAME: COMMAND").
std::string printed_command(const std::string& log, const std::string& name) {
  const std::string prefix = "external " + name + ": ";
  if (!wait_for_text(log, prefix, 60)) return "";
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  return "";
}

/// Rows of latency.csv for `agent` whose status is ok.
int ok_rows(const std::string& dir, const std::string& agent) {
  std::ifstream in(dir + "/latency.csv");
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find("," + agent + ",") != std::string::npos && line.size() > 3 && line.substr(line.size() - 3) == ",ok")
      ++n;
  return n;
}

// The external sheep is herd's own binary from the printed line, through a shell: the same
// arithmetic as the all-herd run, so the lockstep trajectory is the same, byte for byte.
TEST(External, PrintedCommandJoinsAndTheTrajectoryIsTheAllHerdOne) {
  const std::string dir = fresh_dir("external_sheep4"), all = fresh_dir("external_all_herd");
  const pid_t run_pid = start_run(dir, 150, {"--external", "sheep-4"});
  const std::string command = printed_command(dir + ".log", "sheep-4");
  ASSERT_FALSE(command.empty()) << read_file(dir + ".log");
  EXPECT_NE(command.find("--run-id"), std::string::npos) << command;
  EXPECT_NE(command.find("HERD_PROFILES="), std::string::npos) << command;
  const pid_t sheep = spawn({"/bin/bash", "-c", command}, dir + ".sheep-4.log");
  ASSERT_EQ(wait_for(run_pid, 240), 0) << read_file(dir + ".log");
  EXPECT_EQ(wait_for(sheep, 30), 0) << read_file(dir + ".sheep-4.log");

  const auto s = read_json(dir + "/summary.json");
  EXPECT_TRUE(s["reached_goal"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["commands_missed"].get<int>(), 0);
  EXPECT_EQ(s["external_agents"], nlohmann::json({"sheep-4"}));
  EXPECT_TRUE(s["processes"]["sheep-4"]["external"].get<bool>());
  EXPECT_TRUE(s["processes"]["sheep-4"]["cpu_s"].is_null());  // not known, not invented
  EXPECT_GT(ok_rows(dir, "sheep-4"), 100);

  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", all, "--domain", "151",
                        "--no-plot", "--transport", "udp"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string trajectory = read_file(all + "/trajectory.csv");
  ASSERT_GT(trajectory.size(), 1000u);
  EXPECT_TRUE(trajectory == read_file(dir + "/trajectory.csv")) << "the external sheep changed the trajectory";
  EXPECT_EQ(read_json(all + "/summary.json")["state_digest"], read_json(dir + "/summary.json")["state_digest"])
      << "the external sheep changed the states";
}

TEST(External, AnAgentThatNeverComesIsAStartupTimeoutNamingIt) {
  const std::string dir = fresh_dir("external_never");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain", "152",
                        "--no-plot", "--external", "sheepdog,sheep-2", "--startup-timeout", "4"},
                       60);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("external sheepdog: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("startup timeout after 4 s: missing sheepdog, sheep-2"), std::string::npos) << r.output;
  const auto s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["end_reason"], "startup timeout");
  EXPECT_FALSE(s["reached_goal"].get<bool>());
}

TEST(External, UnknownOrDuplicateNamesAreBadInputNamingTheFlagAndTheKnownNames) {
  for (const std::string names : {"sheep-9", "world", "sheep-4,sheep-4"}) {
    const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out",
                          fresh_dir("external_bad"), "--domain", "152", "--external", names},
                         30);
    EXPECT_EQ(r.exit_code, 2) << names << ": " << r.output;
    EXPECT_NE(r.output.find("--external"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("known: sheepdog, sheep-1, sheep-2, sheep-3, sheep-4"), std::string::npos) << r.output;
  }
}

// Only --id and --domain: the sheep finds the one run announced there and says which.
TEST(External, AnAgentWithoutRunIdJoinsTheOneRunOnItsDomain) {
  const std::string dir = fresh_dir("external_no_run_id");
  const pid_t run_pid = start_run(dir, 153, {"--external", "sheep-1"});
  const std::string command = printed_command(dir + ".log", "sheep-1");
  const auto at = command.find("--run-id ");
  ASSERT_NE(at, std::string::npos) << read_file(dir + ".log");
  const std::string run_id = command.substr(at + 9, command.find(' ', at + 9) - at - 9);
  const pid_t sheep = spawn({bin("herd-sheep"), "--id", "1", "--domain", "153"}, dir + ".sheep-1.log");
  ASSERT_EQ(wait_for(run_pid, 240), 0) << read_file(dir + ".log");
  EXPECT_EQ(wait_for(sheep, 30), 0);
  const auto s = read_json(dir + "/summary.json");
  EXPECT_TRUE(s["reached_goal"].get<bool>());
  EXPECT_NE(read_file(dir + ".sheep-1.log").find("joining run " + run_id + ","), std::string::npos)
      << read_file(dir + ".sheep-1.log");
}

// Two runs announced on one domain (two announcers of this test): exit 2, both run ids listed.
TEST(External, AnAgentWithoutRunIdRefusesToChooseBetweenRuns) {
  setenv("HERD_PROFILES", HERD_PROFILES_FILE, 1);
  dds::Node a(154, "herd-world"), b(154, "herd-world");
  for (auto* node : {&a, &b}) {
    auto& w = node->writer<msg::ScenarioAnnouncementPubSubType>(dds::kScenarioTopic, dds::kDurableWriter);
    msg::ScenarioAnnouncement announcement;
    announcement.run_id(node == &a ? "run-one" : "run-two");
    announcement.protocol_version(msg::HERD_PROTOCOL_VERSION);
    announcement.yaml(read_file(source("scenarios/open_field.yaml")));
    ASSERT_TRUE(w.write(announcement));
  }
  const Result r = run({bin("herd-sheep"), "--id", "1", "--domain", "154", "--wait", "20"}, 40);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--run-id is required"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run-one, run-two"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace herd::test
