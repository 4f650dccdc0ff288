// The world's responses to agents that break the protocol, through real processes: a misbehaving
// agent (herd-rogue-agent) beside `herd run --external`, each response as docs/protocol.md says.
#include "harness.hpp"

#include "herd/dds/node.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"
#include "herd/local_run.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace herd::test {
namespace {

using namespace std::chrono_literals;

/// herd run of open_field with sheep 4 left out; its run id from the printed command.
struct ExternalRun {
  std::string dir;
  pid_t pid = -1;
  std::string command;  ///< the line that starts herd-sheep as sheep 4
  std::string run_id;
};

ExternalRun start_run(const std::string& name, int domain, const std::vector<std::string>& extra = {},
                      const std::string& agent = "sheep-4",
                      const std::string& scenario = source("scenarios/open_field.yaml")) {
  ExternalRun r;
  r.dir = fresh_dir(name);
  std::vector<std::string> argv{bin("herd"), "run", scenario, "--out", r.dir, "--domain",
                                std::to_string(domain), "--no-plot", "--external", agent};
  argv.insert(argv.end(), extra.begin(), extra.end());
  // An earlier run's log would show an earlier run's command (and run id).
  std::filesystem::remove(r.dir + ".log");
  r.pid = spawn(argv, r.dir + ".log");
  const std::string prefix = "external " + agent + ": ";
  if (!wait_for_text(r.dir + ".log", prefix, 60)) return r;
  std::ifstream in(r.dir + ".log");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) r.command = line.substr(prefix.size());
  const auto at = r.command.find("--run-id ");
  if (at != std::string::npos) r.run_id = r.command.substr(at + 9, r.command.find(' ', at + 9) - at - 9);
  return r;
}

pid_t rogue(const ExternalRun& r, int domain, const std::string& how, int id, double seconds = 5) {
  return spawn({bin("herd-rogue-agent"), "--misbehave", how, "--id", std::to_string(id), "--domain",
                std::to_string(domain), "--run-id", r.run_id, "--transport", "udp", "--seconds", std::to_string(seconds)},
               r.dir + ".rogue.log");
}

pid_t real_sheep_4(const ExternalRun& r) { return spawn({"/bin/bash", "-c", r.command}, r.dir + ".sheep-4.log"); }

std::uint64_t reference_ticks() {
  const Scenario scenario = load_scenario(source("scenarios/open_field.yaml"));
  return run_local(scenario).ticks;
}

// The world refuses a hello of another version, names both versions, and waits on for the
// agent: a run whose sheep never says a hello it can accept ends at the startup timeout.
TEST(Protocol, AHelloOfAnotherVersionIsRefusedNamingBothAndTheRunTimesOut) {
  const ExternalRun r = start_run("protocol_version", 150, {"--startup-timeout", "6"});
  ASSERT_FALSE(r.run_id.empty()) << read_file(r.dir + ".log");
  const pid_t bad = rogue(r, 150, "version", 4, 8);
  EXPECT_EQ(wait_for(r.pid, 60), 3) << read_file(r.dir + ".log");
  wait_for(bad, 20);
  const std::string events = read_file(r.dir + "/events.log");
  EXPECT_NE(events.find("refused a hello from sheep-4: it speaks protocol version 99, this world " +
                        std::to_string(msg::HERD_PROTOCOL_VERSION)),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("startup timeout: missing sheep-4"), std::string::npos) << events;
}

// An agent refuses a world of another version, naming both (exit 3).
TEST(Protocol, AnAgentLeavesAWorldOfAnotherVersion) {
  setenv("HERD_PROFILES", HERD_PROFILES_FILE, 1);
  dds::Node world(151, "herd-world");
  auto& w = world.writer<msg::ScenarioAnnouncementPubSubType>(dds::kScenarioTopic, dds::kDurableWriter);
  msg::ScenarioAnnouncement a;
  a.run_id("old-world");
  a.protocol_version(1);
  a.yaml(read_file(source("scenarios/open_field.yaml")));
  ASSERT_TRUE(w.write(a));
  const Result r = run({bin("herd-sheep"), "--id", "1", "--domain", "151", "--run-id", "old-world", "--wait", "20"}, 40);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("speaks protocol version 1, this agent " + std::to_string(msg::HERD_PROTOCOL_VERSION)),
            std::string::npos)
      << r.output;
}

// A hello for an id the scenario lacks is ignored and reported once; the run goes on.
TEST(Protocol, AHelloForAnIdTheScenarioLacksIsReportedAndTheRunGoesOn) {
  const ExternalRun r = start_run("protocol_unknown_id", 152);
  ASSERT_FALSE(r.run_id.empty()) << read_file(r.dir + ".log");
  const pid_t bad = rogue(r, 152, "unknown", 9, 3);
  EXPECT_EQ(wait_for(bad, 40), 0) << read_file(r.dir + ".rogue.log");
  const pid_t sheep = real_sheep_4(r);
  EXPECT_EQ(wait_for(r.pid, 240), 0) << read_file(r.dir + ".log");
  wait_for(sheep, 30);
  const std::string events = read_file(r.dir + "/events.log");
  EXPECT_NE(events.find("ignored a hello for sheep-9: scenario 'open_field' has no such agent"), std::string::npos)
      << events;
  EXPECT_TRUE(read_json(r.dir + "/summary.json")["reached_goal"].get<bool>());
}

// A second writer on a taken agent's topic, without a hello: ignored, counted, reported; the
// run is the one it would have been (its tick count is the in-process reference's).
TEST(Protocol, ASecondWriterForATakenAgentIsIgnoredAndCounted) {
  const ExternalRun r = start_run("protocol_foreign", 153);
  ASSERT_FALSE(r.run_id.empty()) << read_file(r.dir + ".log");
  const pid_t bad = rogue(r, 153, "foreign", 2, 60);
  std::this_thread::sleep_for(2s);  // its endpoints matched before the run ticks
  const pid_t sheep = real_sheep_4(r);
  EXPECT_EQ(wait_for(r.pid, 240), 0) << read_file(r.dir + ".log");
  wait_for(sheep, 30);
  kill(bad, SIGTERM);
  wait_for(bad, 20);
  const auto s = read_json(r.dir + "/summary.json");
  EXPECT_TRUE(s["reached_goal"].get<bool>());
  EXPECT_GT(s["foreign_commands"].get<int>(), 0) << s.dump(2);
  EXPECT_EQ(s["ticks"].get<std::uint64_t>(), reference_ticks());
  EXPECT_NE(read_file(r.dir + "/events.log").find("foreign writer on herd/cmd/sheep_2: ignored"), std::string::npos);
}

// NaN velocities are rejected, counted and logged; the previous velocity stays and the run goes on.
TEST(Protocol, ANanVelocityIsRejectedAndTheRunGoesOn) {
  const ExternalRun r = start_run("protocol_nan", 154);
  ASSERT_FALSE(r.run_id.empty()) << read_file(r.dir + ".log");
  const pid_t bad = rogue(r, 154, "nan", 4);
  EXPECT_EQ(wait_for(r.pid, 240), 0) << read_file(r.dir + ".log");
  EXPECT_EQ(wait_for(bad, 30), 0) << read_file(r.dir + ".rogue.log");
  const auto s = read_json(r.dir + "/summary.json");
  EXPECT_TRUE(s["reached_goal"].get<bool>());
  EXPECT_EQ(s["commands_rejected"].get<int>(), 5) << s.dump(2);
  EXPECT_EQ(s["agents"]["sheep-4"]["commands_rejected"].get<int>(), 5);
  EXPECT_NE(read_file(r.dir + "/events.log").find("rejected a command that is not finite from sheep-4"),
            std::string::npos);
}

// A command tagged with a tick the world has not sent is not applied, counted and reported
// once; for the tick it was meant for the command is missing (held), and the run goes on.
TEST(Protocol, ACommandWithAWrongTickIsNotAppliedAndTheRunGoesOn) {
  const ExternalRun r = start_run("protocol_tick", 150);
  ASSERT_FALSE(r.run_id.empty()) << read_file(r.dir + ".log");
  const pid_t bad = rogue(r, 150, "tick", 4);
  EXPECT_EQ(wait_for(r.pid, 240), 0) << read_file(r.dir + ".log");
  EXPECT_EQ(wait_for(bad, 30), 0) << read_file(r.dir + ".rogue.log");
  const auto s = read_json(r.dir + "/summary.json");
  EXPECT_TRUE(s["reached_goal"].get<bool>());
  EXPECT_EQ(s["commands_wrong_tick"].get<int>(), 3) << s.dump(2);
  EXPECT_EQ(s["agents"]["sheep-4"]["commands_wrong_tick"].get<int>(), 3);
  EXPECT_GE(s["agents"]["sheep-4"]["commands_missed"].get<int>(), 3);
  EXPECT_NE(read_file(r.dir + "/events.log").find("sheep-4 tagged a command with tick 1050 at tick 50"),
            std::string::npos)
      << read_file(r.dir + "/events.log");
}

/// open_field cut to `max_time` simulated seconds, written beside the run directories.
std::string open_field_until(double max_time, const std::string& name) {
  std::string text = read_file(source("scenarios/open_field.yaml"));
  const std::string key = "max_time: 300";
  const auto at = text.find(key);
  if (at == std::string::npos) return {};
  text.replace(at, key.size(), "max_time: " + std::to_string(max_time));
  const std::string path = fresh_dir(name) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// open_field with herd-rogue-agent as the sheepdog (`how`), run to its end with `exit_code`;
/// the summary and events.log it leaves.
struct DogRun {
  nlohmann::json summary;
  std::string events;
};
DogRun rogue_sheepdog_run(const std::string& name, int domain, const std::string& how, int exit_code,
                          const std::string& scenario = source("scenarios/open_field.yaml")) {
  const ExternalRun r = start_run(name, domain, {}, "sheepdog", scenario);
  EXPECT_FALSE(r.run_id.empty()) << read_file(r.dir + ".log");
  if (r.run_id.empty()) return {};
  const pid_t bad = rogue(r, domain, how, 0);
  EXPECT_EQ(wait_for(r.pid, 240), exit_code) << read_file(r.dir + ".log");
  EXPECT_EQ(wait_for(bad, 30), 0) << read_file(r.dir + ".rogue.log");
  return {read_json(r.dir + "/summary.json"), read_file(r.dir + "/events.log")};
}

// The world judges the outcome: a sheepdog that stands still and claims DONE from its first
// command does not end the run; every claim is refused and counted, events.log says so once,
// and the run ends at max_time as not reached (exit 1).
TEST(Protocol, ASheepdogThatClaimsTheGoalFromTheStartIsRefused) {
  const std::string scenario = open_field_until(5, "protocol_liar_scenario");
  ASSERT_FALSE(scenario.empty()) << "open_field.yaml has no 'max_time: 300' to cut";
  const DogRun d = rogue_sheepdog_run("protocol_liar", 184, "liar", 1, scenario);
  ASSERT_FALSE(d.summary.is_null());
  const auto& s = d.summary;
  EXPECT_FALSE(s["reached_goal"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "max_time reached");
  EXPECT_EQ(s["exit_code"].get<int>(), 1);
  // One claim a tick answered in time, of ticks 0 .. 499 (tick 500 is max_time's row).
  const auto& dog = s["agents"]["sheepdog"];
  EXPECT_EQ(dog["claims_refused"].get<int>(), 500 - dog["commands_missed"].get<int>()) << dog.dump(2);
  EXPECT_GT(dog["claims_refused"].get<int>(), 400) << dog.dump(2);
  EXPECT_EQ(count_of(d.events, "refused the sheepdog's claim that the goal is reached at tick 0: c_F is "), 1u)
      << d.events;
  EXPECT_EQ(count_of(d.events, "refused the sheepdog's claim"), 1u) << d.events;
}

// A phase the world does not know is rejected, never mapped to another phase: the command is
// counted and logged, the previous guidance and velocity stay, and the run goes on to the goal.
TEST(Protocol, AnUnknownPhaseIsRejectedAndTheRunGoesOn) {
  const DogRun d = rogue_sheepdog_run("protocol_phase", 185, "phase", 0);
  ASSERT_FALSE(d.summary.is_null());
  EXPECT_TRUE(d.summary["reached_goal"].get<bool>());
  EXPECT_EQ(d.summary["agents"]["sheepdog"]["commands_rejected"].get<int>(), 5) << d.summary.dump(2);
  EXPECT_EQ(d.summary["end_reason"].get<std::string>(), "goal reached");
  EXPECT_EQ(count_of(d.events, "rejected a command with a phase the world does not know (7) from sheepdog"), 5u);
}

// A waypoint index the scenario does not have is rejected the same way.
TEST(Protocol, AnOutOfRangeWaypointIsRejectedAndTheRunGoesOn) {
  const DogRun d = rogue_sheepdog_run("protocol_waypoint", 186, "waypoint", 0);
  ASSERT_FALSE(d.summary.is_null());
  EXPECT_TRUE(d.summary["reached_goal"].get<bool>());
  EXPECT_EQ(d.summary["agents"]["sheepdog"]["commands_rejected"].get<int>(), 3) << d.summary.dump(2);
  EXPECT_NE(d.events.find("rejected a command with a waypoint the scenario does not have (99"), std::string::npos);
}

}  // namespace
}  // namespace herd::test
