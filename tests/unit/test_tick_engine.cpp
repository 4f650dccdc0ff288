// Unit tests of the tick engine the world and --in-process share, and of the command ledger.
#include "herd/command_ledger.hpp"
#include "herd/file_io.hpp"
#include "herd/run_recorder.hpp"
#include "herd/scenario.hpp"
#include "herd/tick_engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace herd {
namespace {

namespace fs = std::filesystem;

Scenario short_run(double max_time) {
  std::string text;
  {
    std::ifstream in(std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::size_t at = text.find("simulation:");
  text = text.substr(0, at) + "simulation: {dt: 0.01, max_time: " + std::to_string(max_time) + "}\n" +
         text.substr(text.find('\n', at) + 1);
  return build_scenario(parse_scenario(text, "short_run.yaml"));
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("herd-tick-engine-" + name);
  fs::remove_all(d);
  return d;
}

TEST(TickEngine, MaxTimeEndsWithOneMoreRowThatIsNotIntegrated) {
  const Scenario s = short_run(0.05);
  const fs::path dir = fresh_dir("max-time");
  std::optional<RunEnd> end;
  {
    RunRecorder recorder(dir.string(), s);
    TickEngine engine(s, &recorder);
    EXPECT_EQ(engine.max_ticks(), 5u);
    int ticks = 0;
    while (!(end = engine.begin_tick())) {
      engine.command(kSheepdogId, Vec2(1.0, 0.0));
      ASSERT_FALSE(engine.close_tick());
      engine.advance();
      ++ticks;
    }
    EXPECT_EQ(ticks, 5);
    EXPECT_EQ(engine.world().tick(), 5u);
    recorder.close();
  }
  EXPECT_EQ(*end, RunEnd::MaxTime);
  EXPECT_STREQ(end_reason(*end), "max_time reached");
  EXPECT_EQ(exit_code(*end), 1);
  EXPECT_EQ(lines(read(dir / "trajectory.csv")), 1u + 6u);  // header, ticks 0..4, and tick 5
}

/// Moves the formation so that its c_F sits `off` metres east of the goal (the sheepdog stays).
void formation_at_goal(TickEngine& engine, const Scenario& s, double off) {
  std::vector<Vec2> at = engine.world().positions();
  const Vec2 shift = s.def.goal + Vec2(off, 0.0) - engine.world().c_F();
  for (std::size_t id = 1; id < at.size(); ++id) at[id] += shift;
  engine.world().restore(0, at, std::vector<Vec2>(at.size(), Vec2::Zero()));
}

TEST(TickEngine, TheWorldsGoalTestEndsTheTickBeforeItsStepWhateverTheSheepdogSays) {
  const Scenario s = short_run(10);
  TickEngine engine(s, nullptr);
  formation_at_goal(engine, s, 0.5 * s.def.control.tol_waypoint);
  ASSERT_FALSE(engine.begin_tick());
  engine.guidance(Phase::Pushing, 1);  // no claim at all
  const auto end = engine.close_tick();
  ASSERT_TRUE(end);
  EXPECT_EQ(*end, RunEnd::GoalReached);
  EXPECT_EQ(exit_code(*end), 0);
  EXPECT_EQ(engine.world().tick(), 0u);
  EXPECT_EQ(engine.claims_refused(kSheepdogId), 0u);
}

TEST(TickEngine, ADoneTheWorldDoesNotConfirmIsRefusedCountedLoggedOnceAndTheRunGoesOn) {
  const Scenario s = short_run(10);
  const fs::path dir = fresh_dir("refused");
  {
    RunRecorder recorder(dir.string(), s);
    TickEngine engine(s, &recorder);
    formation_at_goal(engine, s, 1.5 * s.def.control.tol_waypoint);  // near, not within
    for (int k = 0; k < 3; ++k) {
      ASSERT_FALSE(engine.begin_tick());
      engine.guidance(Phase::Done, 1);
      ASSERT_FALSE(engine.close_tick()) << "tick " << k;
      engine.advance();
    }
    ASSERT_FALSE(engine.begin_tick());
    ASSERT_FALSE(engine.close_tick());  // no command this tick: no claim
    EXPECT_EQ(engine.claims_refused(kSheepdogId), 3u);
    EXPECT_EQ(engine.claims_refused(1), 0u);
    recorder.close();
  }
  const std::string events = read(dir / "events.log");
  char want[160];
  std::snprintf(want, sizeof want, "refused the sheepdog's claim that the goal is reached at tick 0: c_F is %.3f m",
                1.5 * s.def.control.tol_waypoint);
  EXPECT_NE(events.find(want), std::string::npos) << events;
  EXPECT_EQ(events.find("refused", events.find("refused") + 1), std::string::npos) << events;
}

TEST(TickEngine, GivingUpCannotFakeTheGoalAndTheGoalBeatsGivingUp) {
  const Scenario s = short_run(10);
  TickEngine far(s, nullptr);
  far.guidance(Phase::Stalled, 1);
  EXPECT_EQ(far.close_tick(), std::optional<RunEnd>(RunEnd::Stalled));
  TickEngine near(s, nullptr);
  formation_at_goal(near, s, 0.0);
  near.guidance(Phase::Blocked, 1);
  EXPECT_EQ(near.close_tick(), std::optional<RunEnd>(RunEnd::GoalReached));
}

TEST(TickEngine, WaypointsOfTheScenarioAreValidOthersAreNot) {
  const Scenario s = short_run(10);
  TickEngine engine(s, nullptr);
  const std::size_t n = std::max<std::size_t>(s.plan.waypoints.size(), 2);
  EXPECT_EQ(engine.waypoint_count(), n);
  EXPECT_TRUE(engine.valid_waypoint(0));
  EXPECT_TRUE(engine.valid_waypoint(n - 1));
  EXPECT_FALSE(engine.valid_waypoint(n));
}

/// The digest and trajectory.csv of 20 ticks with the sheepdog commanded `v`.
std::pair<std::string, std::string> twenty_ticks(const Scenario& s, const Vec2& v, const std::string& name) {
  const fs::path dir = fresh_dir(name);
  std::string digest;
  {
    RunRecorder recorder(dir.string(), s);
    TickEngine engine(s, &recorder);
    for (int k = 0; k < 20; ++k) {
      EXPECT_FALSE(engine.begin_tick());
      engine.command(kSheepdogId, v);
      EXPECT_FALSE(engine.close_tick());
      engine.advance();
    }
    digest = engine.state_digest().hex();
    recorder.close();
  }
  return {digest, read(dir / "trajectory.csv")};
}

// Six decimals in trajectory.csv hide a difference in the last bits; the digest does not.
TEST(TickEngine, TheStateDigestSeesWhatTheTrajectoryRoundsAway) {
  const Scenario s = short_run(10);
  const auto a = twenty_ticks(s, Vec2(0.3, 0.2), "digest-a"), again = twenty_ticks(s, Vec2(0.3, 0.2), "digest-b");
  const auto nudged = twenty_ticks(s, Vec2(0.3 + 1e-12, 0.2), "digest-c");
  EXPECT_EQ(a.first.size(), 16u);
  EXPECT_EQ(a.first, again.first);
  EXPECT_EQ(a.second, nudged.second);  // the same file ...
  EXPECT_NE(a.first, nudged.first);    // ... not the same states
}

TEST(TickEngine, StallEndsTheRun) {
  const Scenario s = short_run(10);
  TickEngine engine(s, nullptr);
  engine.guidance(Phase::Stalled, 1);
  EXPECT_EQ(engine.close_tick(), std::optional<RunEnd>(RunEnd::Stalled));
}

TEST(TickEngine, ABlockedFormationEndsTheRunWithItsOwnReason) {
  const Scenario s = short_run(10);
  TickEngine engine(s, nullptr);
  engine.guidance(Phase::Blocked, 1);
  const auto end = engine.close_tick();
  ASSERT_EQ(end, std::optional<RunEnd>(RunEnd::Blocked));
  EXPECT_STREQ(end_reason(*end), "the formation cannot be pushed on");
  EXPECT_EQ(exit_code(*end), 1);
}

TEST(TickEngine, GuidanceChangesAndContactsGoToEventsOnce) {
  const Scenario s = short_run(10);
  const fs::path dir = fresh_dir("events");
  {
    RunRecorder recorder(dir.string(), s);
    TickEngine engine(s, &recorder);
    engine.guidance(Phase::Positioning, 1);  // no change: no event
    engine.guidance(Phase::Pushing, 1);
    engine.guidance(Phase::Positioning, 2);
    // The sheepdog starts at (0.5, 0.5) with speed 1: going down it meets the arena's edge after
    // 50 ticks, and every step after that is refused.
    engine.command(kSheepdogId, Vec2(0.0, -1.0));
    for (int k = 0; k < 60; ++k) engine.advance();
    EXPECT_TRUE(engine.in_contact()[kSheepdogId]);
    EXPECT_GE(engine.metrics().contacts_per_agent().at(kSheepdogId), 5u);
    recorder.close();
  }
  const std::string events = read(dir / "events.log");
  EXPECT_NE(events.find("phase pushing"), std::string::npos) << events;
  EXPECT_NE(events.find("waypoint 1 reached, now 2"), std::string::npos) << events;
  EXPECT_EQ(lines(events), 4u) << events;  // two phase lines, one waypoint line, one contact line
  EXPECT_NE(events.find("contact: sheepdog blocked"), std::string::npos) << events;
}

TEST(TickEngine, RejectsACommandThatIsNotFinite) {
  const Scenario s = short_run(10);
  TickEngine engine(s, nullptr);
  EXPECT_TRUE(engine.command(1, Vec2(0.1, 0.0)));
  EXPECT_FALSE(engine.command(1, Vec2(std::nan(""), 0.0)));
  EXPECT_DOUBLE_EQ(engine.world().command(1).x(), 0.1);
}

TEST(CommandLedger, AnAgentIsLostAfterSoManyMissesInARow) {
  CommandLedger ledger(3);
  for (int k = 0; k + 1 < CommandLedger::kLostAfterMisses; ++k) EXPECT_FALSE(ledger.missed(k, 2));
  ledger.answered(2);  // one answer starts the count again
  for (int k = 0; k + 1 < CommandLedger::kLostAfterMisses; ++k) EXPECT_FALSE(ledger.missed(100 + k, 2));
  EXPECT_TRUE(ledger.missed(200, 2));
  EXPECT_EQ(ledger.agent(2).missed, 2u * (CommandLedger::kLostAfterMisses - 1) + 1);
  EXPECT_TRUE(ledger.mark_down(2));
  EXPECT_FALSE(ledger.mark_down(2));
  EXPECT_EQ(ledger.up(), (std::vector<bool>{true, true, false}));
  EXPECT_TRUE(ledger.mark_up(2));
  EXPECT_EQ(ledger.agent(2).consecutive_misses, 0);
}

TEST(CommandLedger, ALateCommandIsNoLongerPendingAndOldMissesAreWrittenOff) {
  CommandLedger ledger(2);
  ledger.missed(10, 1);
  ledger.missed(11, 1);
  ledger.missed(12, 0);
  ledger.late(11, 1);
  EXPECT_EQ(ledger.agent(1).late, 1u);
  EXPECT_TRUE(ledger.settle(10 + CommandLedger::kLateHorizonTicks - 1, false).empty());
  const auto lost = ledger.settle(10 + CommandLedger::kLateHorizonTicks, false);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], std::make_pair(std::uint64_t{10}, 1));
  EXPECT_EQ(ledger.settle(0, true).size(), 1u);  // tick 12 of agent 0, at the end
  EXPECT_EQ(ledger.lost_commands(), 2u);
  EXPECT_TRUE(ledger.state().pending.empty());
}

TEST(CommandLedger, RestoreRefusesAnotherAgentCount) {
  CommandLedger ledger(3);
  LedgerState other;
  other.agents.resize(4);
  EXPECT_THROW(ledger.restore(other), std::invalid_argument);
}

TEST(CheckedFile, AFullDiskIsAWriteErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  try {
    CheckedFile f("/dev/full", "w");
    for (int k = 0; k < 10000; ++k) f.printf("%d,", k);
    f.close();
    FAIL() << "writing to /dev/full succeeded";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_file_atomic("/nonexistent-dir/x.json", "{}"), WriteError);
}

}  // namespace
}  // namespace herd
