// Unit tests of the scenario loader: shipped scenarios build, and every bad input names its file and field.
#include "herd/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#ifndef HERD_SOURCE_DIR
#error "HERD_SOURCE_DIR must name the source tree (CMake defines it)"
#endif

using namespace herd;

namespace {

// A valid scenario; each bad input below is this text with one small edit.
const std::string kBase = R"(name: test
arena: {origin: [0.0, 0.0], size: [15.0, 15.0]}
obstacles:
  - [3.0, 4.0, 2.0, 4.0]
  - [7.0, 1.0, 1.5, 5.0]
formation:
  sheep:
    - {id: 1, position: [1.5, 2.5]}
    - {id: 2, position: [2.5, 2.5]}
    - {id: 3, position: [2.5, 1.5]}
    - {id: 4, position: [1.5, 1.5], max_speed: 1.2}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]
  max_speed: 0.9
sheepdog: {position: [0.5, 0.5], speed: 1.1}
goal: [13.0, 13.0]
control: {eta: 0.8, eta_bar: 1.6, eps_d: 0.02, eps_f: 0.06, tol_position: 0.15, tol_waypoint: 0.25}
map: {margin: 0.9}
simulation: {dt: 0.02, max_time: 200, mode: realtime, deadline_ms: 500, miss_policy: zero}
)";

// kBase with its one occurrence of `from` replaced by `to`; a typo in a test must not go unnoticed.
std::string with(const std::string& from, const std::string& to, std::string text = kBase) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw std::logic_error("test edit: '" + from + "' does not occur exactly once");
  return text.replace(at, from.size(), to);
}

::testing::AssertionResult matches(const ScenarioError& e, const std::string& file, const std::string& field,
                                   const std::string& word) {
  const std::string what = e.what();
  if (e.field() != field) return ::testing::AssertionFailure() << "field '" << e.field() << "' in: " << what;
  if (what.rfind(file + ": " + field + ": ", 0) != 0) return ::testing::AssertionFailure() << "not FILE: FIELD: PROBLEM: " << what;
  if (what.find(word) == std::string::npos) return ::testing::AssertionFailure() << "no '" << word << "' in: " << what;
  if (what.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "more than one line: " << what;
  return ::testing::AssertionSuccess();
}

// parse_scenario must refuse `text` with a message about `field` that contains `word`.
::testing::AssertionResult parse_fails(const std::string& text, const std::string& field, const std::string& word) {
  try {
    parse_scenario(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return matches(e, "bad.yaml", field, word);
  }
  return ::testing::AssertionFailure() << "parse_scenario accepted the input";
}

// The text parses, and build_scenario refuses it with a message about `field` that contains `word`.
::testing::AssertionResult build_fails(const std::string& text, const std::string& field, const std::string& word) {
  ScenarioDef def = parse_scenario(text, "bad.yaml");
  try {
    build_scenario(std::move(def));
  } catch (const ScenarioError& e) {
    return matches(e, "bad.yaml", field, word);
  }
  return ::testing::AssertionFailure() << "build_scenario accepted the input";
}

std::string shipped(const std::string& name) { return std::string(HERD_SOURCE_DIR) + "/scenarios/" + name + ".yaml"; }

}  // namespace

// ---- shipped scenarios ----

class ShippedScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedScenario, LoadsAndHasAPlan) {
  const Scenario s = load_scenario(shipped(GetParam()));
  EXPECT_EQ(s.def.name, GetParam());
  EXPECT_EQ(s.def.source, shipped(GetParam()));
  EXPECT_GE(s.eps, s.formation.R_F);
  EXPECT_LT(s.eps, s.formation.R_F + kCellSize + 1e-9);
  ASSERT_GE(s.plan.waypoints.size(), 2u);
  EXPECT_EQ(s.plan.path.front(), *s.map.cell_of(s.c_F0));
  EXPECT_EQ(s.plan.path.back(), *s.map.cell_of(s.def.goal));
  EXPECT_GT(s.plan.path_length_m, (s.def.goal - s.c_F0).norm() - 0.2);
  EXPECT_TRUE(s.formation.warnings.empty());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenario,
                         ::testing::Values("open_field", "corridor", "leader_follower", "large_formation"));

TEST(Scenario, OpenFieldValues) {
  const Scenario s = load_scenario(shipped("open_field"));
  EXPECT_EQ(s.def.obstacles.size(), 4u);
  EXPECT_DOUBLE_EQ(s.def.obstacles[1].x, 7.0);
  EXPECT_DOUBLE_EQ(s.def.obstacles[1].w, 5.0);
  ASSERT_EQ(s.def.sheep.size(), 4u);
  EXPECT_EQ(s.def.sheep[2].id, 3);
  EXPECT_TRUE(s.def.sheep[2].position.isApprox(Vec2(2.5, 1.5)));
  EXPECT_EQ(s.def.edges[3], std::make_pair(4, 1));
  EXPECT_TRUE(s.c_F0.isApprox(Vec2(2.0, 2.0)));
  EXPECT_NEAR(s.formation.R_F, std::sqrt(0.5), 1e-9);
  EXPECT_DOUBLE_EQ(s.eps, 0.8);
  EXPECT_EQ(s.formation.structure, Structure::ThreeColeader);
}

TEST(Scenario, LeaderFollowerAndLargeFormationStructure) {
  EXPECT_EQ(load_scenario(shipped("leader_follower")).formation.structure, Structure::LeaderFollower);
  const Scenario large = load_scenario(shipped("large_formation"));
  EXPECT_EQ(large.formation.structure, Structure::ThreeColeader);
  EXPECT_GE(large.formation.ids.size(), 8u);
  EXPECT_FALSE(large.def.margin.has_value());
  EXPECT_DOUBLE_EQ(large.eps, 1.5);  // R_F = sqrt(2) rounded up to the next 0.1 m
}

// ---- values and defaults ----

TEST(Scenario, ParsesEveryField) {
  const ScenarioDef d = parse_scenario(kBase, "good.yaml");
  EXPECT_EQ(d.source, "good.yaml");
  EXPECT_EQ(d.name, "test");
  EXPECT_DOUBLE_EQ(d.arena.l, 15.0);
  EXPECT_DOUBLE_EQ(d.sheep_max_speed, 0.9);
  EXPECT_DOUBLE_EQ(d.dog_speed, 1.1);
  EXPECT_TRUE(d.dog_position.isApprox(Vec2(0.5, 0.5)));
  EXPECT_TRUE(d.goal.isApprox(Vec2(13.0, 13.0)));
  EXPECT_DOUBLE_EQ(d.control.eta, 0.8);
  EXPECT_DOUBLE_EQ(d.control.eta_bar, 1.6);
  EXPECT_DOUBLE_EQ(d.control.eps_d, 0.02);
  EXPECT_DOUBLE_EQ(d.control.eps_f, 0.06);
  EXPECT_DOUBLE_EQ(d.control.tol_position, 0.15);
  EXPECT_DOUBLE_EQ(d.control.tol_waypoint, 0.25);
  EXPECT_EQ(d.margin, std::optional<double>(0.9));
  EXPECT_DOUBLE_EQ(d.simulation.dt, 0.02);
  EXPECT_DOUBLE_EQ(d.simulation.max_time, 200.0);
  EXPECT_EQ(d.simulation.mode, TimeMode::Realtime);
  EXPECT_EQ(d.simulation.deadline_ms, std::optional<double>(500.0));
  EXPECT_EQ(d.simulation.miss_policy, MissPolicy::Zero);
  EXPECT_TRUE(d.faults.empty());
}

TEST(Scenario, OptionalSectionsDefault) {
  const std::string minimal = R"(name: minimal
arena: {origin: [0.0, 0.0], size: [10.0, 10.0]}
formation:
  sheep: [{id: 1, position: [1.5, 2.5]}, {id: 2, position: [2.5, 2.5]}, {id: 3, position: [2.0, 1.5]}]
  edges: [[1, 2], [2, 3], [3, 1]]
sheepdog: {position: [0.5, 0.5]}
goal: [8.0, 8.0]
)";
  const ScenarioDef d = parse_scenario(minimal, "min.yaml");
  EXPECT_TRUE(d.obstacles.empty());
  EXPECT_DOUBLE_EQ(d.sheep_max_speed, 1.0);
  EXPECT_DOUBLE_EQ(d.dog_speed, 1.0);
  EXPECT_FALSE(d.margin.has_value());
  EXPECT_DOUBLE_EQ(d.control.eta, ControlParams{}.eta);
  EXPECT_DOUBLE_EQ(d.control.eta_bar, ControlParams{}.eta_bar);
  EXPECT_DOUBLE_EQ(d.simulation.dt, 0.01);
  EXPECT_DOUBLE_EQ(d.simulation.max_time, 300.0);
  EXPECT_EQ(d.simulation.mode, TimeMode::Lockstep);
  EXPECT_FALSE(d.simulation.deadline_ms.has_value());  // adaptive
  EXPECT_EQ(d.simulation.miss_policy, MissPolicy::Hold);
  EXPECT_DOUBLE_EQ(d.simulation.checkpoint_s, 1.0);
  EXPECT_TRUE(d.faults.empty());
  const Scenario s = build_scenario(d);
  EXPECT_DOUBLE_EQ(s.eps, std::ceil(s.formation.R_F * 10.0) / 10.0);
}

TEST(Scenario, MaxSpeedOfFallsBackToFormationMaxSpeed) {
  const ScenarioDef d = parse_scenario(kBase, "good.yaml");
  EXPECT_DOUBLE_EQ(d.max_speed_of(4), 1.2);
  EXPECT_DOUBLE_EQ(d.max_speed_of(1), 0.9);
  EXPECT_THROW(d.max_speed_of(9), std::out_of_range);
}

TEST(Scenario, TimeModeNames) {
  EXPECT_STREQ(to_string(TimeMode::Lockstep), "lockstep");
  EXPECT_STREQ(to_string(TimeMode::Realtime), "realtime");
}

TEST(Scenario, MissPolicyNames) {
  EXPECT_STREQ(to_string(MissPolicy::Hold), "hold");
  EXPECT_STREQ(to_string(MissPolicy::Zero), "zero");
  EXPECT_EQ(parse_scenario(with("miss_policy: zero", "miss_policy: hold"), "hold.yaml").simulation.miss_policy,
            MissPolicy::Hold);
}

TEST(Scenario, ParsesFaultsSection) {
  const ScenarioDef d = parse_scenario(kBase + R"(faults:
  seed: 3
  links:
    - {from: any, to: world, loss: 0.1}
    - {from: world, to: sheep-4, loss: {model: gilbert_elliott, p: 0.05, r: 0.5}, delay_ms: 10, jitter_ms: 2}
  crashes:
    - {process: sheep-4, at: 1.5, restart_after: 2}
  partitions:
    - {processes: [sheepdog, sheep-1], from: 3, to: 4}
)",
                                       "faults.yaml");
  EXPECT_EQ(d.faults.seed, 3u);
  ASSERT_EQ(d.faults.links.size(), 2u);
  EXPECT_EQ(d.faults.links[1].to, "sheep-4");
  EXPECT_EQ(d.faults.links[1].loss.model, LossSpec::Model::GilbertElliott);
  EXPECT_DOUBLE_EQ(d.faults.links[1].jitter_ms, 2.0);
  ASSERT_EQ(d.faults.crashes.size(), 1u);
  EXPECT_EQ(d.faults.crashes[0].process, "sheep-4");
  EXPECT_EQ(d.faults.crashes[0].restart_after, std::optional<double>(2.0));
  ASSERT_EQ(d.faults.partitions.size(), 1u);
  EXPECT_TRUE(d.faults.partitioned("sheep-1", 3.5));
  // The rest of the scenario is unaffected, and it still builds.
  EXPECT_EQ(d.name, "test");
  EXPECT_NO_THROW(build_scenario(d));
}

TEST(Scenario, ErrorMessageIsFileFieldProblem) {
  const ScenarioError e("a.yaml", "simulation.dt", "must be > 0");
  EXPECT_STREQ(e.what(), "a.yaml: simulation.dt: must be > 0");
  EXPECT_EQ(e.file(), "a.yaml");
  EXPECT_EQ(e.problem(), "must be > 0");
  EXPECT_STREQ(ScenarioError("a.yaml", "(yaml)", "two\nlines").what(), "a.yaml: (yaml): two lines");
}

TEST(Scenario, DefaultMarginOfExactlyPointEightStaysPointEight) {
  // Sheep on a circle of radius 0.8 round (2, 2): R_F = 0.8 up to rounding, eps must not become 0.9.
  const std::string text = with("[1.5, 1.5], max_speed: 1.2", "[2.0, 1.2]",
                                with("[2.5, 1.5]", "[2.8, 2.0]",
                                     with("[2.5, 2.5]", "[2.0, 2.8]", with("[1.5, 2.5]", "[1.2, 2.0]"))));
  ScenarioDef d = parse_scenario(text, "round.yaml");
  d.margin.reset();
  const Scenario s = build_scenario(d);
  EXPECT_NEAR(s.formation.R_F, 0.8, 1e-9);
  EXPECT_DOUBLE_EQ(s.eps, 0.8);
}

// ---- file and YAML level ----

TEST(ScenarioError, UnreadableFile) {
  try {
    load_scenario_file("/nonexistent/dir/missing.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(matches(e, "/nonexistent/dir/missing.yaml", "(file)", "no such file"));
  }
}

TEST(ScenarioError, MalformedYamlGivesLineAndColumn) {
  EXPECT_TRUE(parse_fails(with("goal: [13.0, 13.0]", "goal: [13.0, 13.0"), "(yaml)", "line 16"));
}

TEST(ScenarioError, MoreThanOneDocument) { EXPECT_TRUE(parse_fails(kBase + "---\nname: other\n", "(yaml)", "one YAML document")); }

TEST(ScenarioError, TopLevelNotAMap) {
  EXPECT_TRUE(parse_fails("- 1\n- 2\n", "(top level)", "expected a map"));
  EXPECT_TRUE(parse_fails("", "(top level)", "nothing"));
}

// ---- keys ----

TEST(ScenarioError, MissingRequiredField) {
  EXPECT_TRUE(parse_fails(with("goal: [13.0, 13.0]\n", ""), "goal", "missing"));
  EXPECT_TRUE(parse_fails(with(", size: [15.0, 15.0]", ""), "arena.size", "missing"));
  EXPECT_TRUE(parse_fails(with("{id: 2, position: [2.5, 2.5]}", "{id: 2}"), "formation.sheep[1].position", "missing"));
  EXPECT_TRUE(parse_fails(with("{position: [0.5, 0.5], speed: 1.1}", "{speed: 1.1}"), "sheepdog.position", "missing"));
}

TEST(ScenarioError, UnknownFieldWithSuggestion) {
  EXPECT_TRUE(parse_fails(with("goal:", "gaol:"), "gaol", "unknown field 'gaol', did you mean 'goal'?"));
  EXPECT_TRUE(parse_fails(with("mode: realtime", "mdoe: realtime"), "simulation.mdoe", "did you mean 'mode'?"));
  EXPECT_TRUE(parse_fails(with("max_speed: 1.2", "max_sped: 1.2"), "formation.sheep[3].max_sped", "did you mean 'max_speed'?"));
}

TEST(ScenarioError, UnknownFieldWithoutSuggestion) {
  const std::string text = with("map: {margin: 0.9}", "map: {margin: 0.9, resolution: 0.1}");
  EXPECT_TRUE(parse_fails(text, "map.resolution", "unknown field 'resolution'"));
  EXPECT_FALSE(parse_fails(text, "map.resolution", "did you mean"));
}

TEST(ScenarioError, DuplicateField) { EXPECT_TRUE(parse_fails(with("name: test\n", "name: test\nname: again\n"), "name", "duplicate field")); }

// ---- types ----

TEST(ScenarioError, StringWhereNumberExpected) {
  EXPECT_TRUE(parse_fails(with("dt: 0.02", "dt: fast"), "simulation.dt", "expected a number, got 'fast'"));
  EXPECT_TRUE(parse_fails(with("dt: 0.02", "dt: \"0.02\""), "simulation.dt", "expected a number, got the string"));
}

TEST(ScenarioError, SectionNotAMap) { EXPECT_TRUE(parse_fails(with("map: {margin: 0.9}", "map: 0.9"), "map", "expected a map")); }

TEST(ScenarioError, PositionWithThreeElements) {
  EXPECT_TRUE(parse_fails(with("[2.5, 1.5]", "[2.5, 1.5, 0.0]"), "formation.sheep[2].position", "expected [x, y], got a list of 3"));
  EXPECT_TRUE(parse_fails(with("goal: [13.0, 13.0]", "goal: 13.0"), "goal", "expected a list"));
}

TEST(ScenarioError, NonFiniteNumber) {
  EXPECT_TRUE(parse_fails(with("eta_bar: 1.6", "eta_bar: .inf"), "control.eta_bar", "finite"));
  EXPECT_TRUE(parse_fails(with("[0.5, 0.5]", "[.nan, 0.5]"), "sheepdog.position[0]", "finite"));
}

TEST(ScenarioError, NameNotAString) { EXPECT_TRUE(parse_fails(with("name: test", "name: [a, b]"), "name", "expected a string")); }

// The name is part of the default run directory: nothing in it may mean anything to a shell.
TEST(ScenarioError, NameWithACharacterOutsideTheRule) {
  EXPECT_TRUE(parse_fails(with("name: test", R"(name: "a'b;touch x")"), "name", "holds the character '''"));
  EXPECT_TRUE(parse_fails(with("name: test", "name: a b"), "name", "only letters, digits, '-', '_' and '.'"));
  EXPECT_TRUE(parse_fails(with("name: test", "name: runs/x"), "name", "'/'"));
  EXPECT_TRUE(parse_fails(with("name: test", R"(name: "")"), "name", "must not be empty"));
  EXPECT_NO_THROW(parse_scenario(with("name: test", "name: Open-field_2.v1"), "ok.yaml"));
}

// ---- arena and obstacles ----

TEST(ScenarioError, ArenaSizeNotPositive) { EXPECT_TRUE(parse_fails(with("size: [15.0, 15.0]", "size: [15.0, 0.0]"), "arena.size", "> 0")); }

TEST(ScenarioError, ArenaOffGrid) {
  EXPECT_TRUE(parse_fails(with("origin: [0.0, 0.0]", "origin: [0.05, 0.0]"), "arena.origin", "grid"));
  EXPECT_TRUE(parse_fails(with("size: [15.0, 15.0]", "size: [15.0, 15.03]"), "arena.size", "grid"));
}

TEST(ScenarioError, ObstacleOffGrid) { EXPECT_TRUE(parse_fails(with("[7.0, 1.0, 1.5, 5.0]", "[7.0, 1.0, 1.55, 5.0]"), "obstacles[1]", "grid")); }

TEST(ScenarioError, ObstacleOutsideArena) { EXPECT_TRUE(parse_fails(with("[3.0, 4.0, 2.0, 4.0]", "[14.0, 4.0, 2.0, 4.0]"), "obstacles[0]", "leaves the arena")); }

TEST(ScenarioError, ObstacleSizeNotPositive) { EXPECT_TRUE(parse_fails(with("[3.0, 4.0, 2.0, 4.0]", "[3.0, 4.0, -2.0, 4.0]"), "obstacles[0]", "> 0")); }

TEST(ScenarioError, ObstacleWrongShape) {
  EXPECT_TRUE(parse_fails(with("[3.0, 4.0, 2.0, 4.0]", "[3.0, 4.0, 2.0]"), "obstacles[0]", "[x, y, length, width]"));
  EXPECT_TRUE(parse_fails(with("  - [3.0, 4.0, 2.0, 4.0]\n", "  - {x: 3.0}\n"), "obstacles[0]", "expected a list"));
}

// ---- sheep and edges ----

TEST(ScenarioError, DuplicateSheepId) { EXPECT_TRUE(parse_fails(with("{id: 3,", "{id: 2,"), "formation.sheep[2].id", "duplicate id 2")); }

TEST(ScenarioError, SheepIdsNotOneToN) { EXPECT_TRUE(parse_fails(with("{id: 3,", "{id: 7,"), "formation.sheep", "id 3 is missing")); }

TEST(ScenarioError, SheepIdNotAnInteger) { EXPECT_TRUE(parse_fails(with("{id: 3,", "{id: 2.5,"), "formation.sheep[2].id", "integer")); }

TEST(ScenarioError, EdgeToUnknownId) { EXPECT_TRUE(parse_fails(with("[4, 3]]", "[4, 5]]"), "formation.edges[4]", "unknown sheep id 5")); }

TEST(ScenarioError, EdgeNotTwoElements) {
  EXPECT_TRUE(parse_fails(with("[3, 1]", "[3, 1, 2]"), "formation.edges[2]", "[i, j]"));
  EXPECT_TRUE(parse_fails(with("[3, 1]", "3"), "formation.edges[2]", "expected a list"));
}

TEST(ScenarioError, SheepPositionOutsideArena) { EXPECT_TRUE(parse_fails(with("[2.5, 1.5]", "[2.5, -1.5]"), "formation.sheep[2].position", "outside the arena")); }

TEST(ScenarioError, SheepdogPositionOutsideArena) { EXPECT_TRUE(parse_fails(with("[0.5, 0.5]", "[15.5, 0.5]"), "sheepdog.position", "outside the arena")); }

TEST(ScenarioError, PositionInsideObstacle) { EXPECT_TRUE(parse_fails(with("[0.5, 0.5]", "[4.0, 5.0]"), "sheepdog.position", "inside obstacles[0]")); }

TEST(ScenarioError, GoalOutsideArena) { EXPECT_TRUE(parse_fails(with("goal: [13.0, 13.0]", "goal: [13.0, 16.0]"), "goal", "outside the arena")); }

// ---- speeds, control, map, simulation ----

TEST(ScenarioError, SpeedsNotPositive) {
  EXPECT_TRUE(parse_fails(with("speed: 1.1", "speed: 0"), "sheepdog.speed", "> 0"));
  EXPECT_TRUE(parse_fails(with("max_speed: 0.9", "max_speed: -1"), "formation.max_speed", "> 0"));
  EXPECT_TRUE(parse_fails(with("max_speed: 1.2", "max_speed: 0.0"), "formation.sheep[3].max_speed", "> 0"));
}

TEST(ScenarioError, DtNotPositive) { EXPECT_TRUE(parse_fails(with("dt: 0.02", "dt: 0"), "simulation.dt", "> 0")); }

TEST(ScenarioError, MaxTimeNotPositive) { EXPECT_TRUE(parse_fails(with("max_time: 200", "max_time: -5"), "simulation.max_time", "> 0")); }

TEST(Scenario, CheckpointInterval) {
  EXPECT_DOUBLE_EQ(parse_scenario(with("miss_policy: zero", "miss_policy: zero, checkpoint_s: 2.5"), "c.yaml")
                       .simulation.checkpoint_s,
                   2.5);
}

TEST(ScenarioError, CheckpointIntervalBad) {
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "miss_policy: zero, checkpoint_s: 0"), "simulation.checkpoint_s", "> 0"));
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "miss_policy: zero, checkpoint_s: 0.01"), "simulation.checkpoint_s",
                          "must be >= dt (0.02 s)"));
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "miss_policy: zero, checkpoint_s: often"), "simulation.checkpoint_s",
                          "expected a number"));
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "miss_policy: zero, checkpoint: 1"), "simulation.checkpoint",
                          "did you mean 'checkpoint_s'?"));
}

TEST(ScenarioError, DeadlineNotPositive) { EXPECT_TRUE(parse_fails(with("deadline_ms: 500", "deadline_ms: 0"), "simulation.deadline_ms", "> 0")); }

TEST(ScenarioError, DeadlineNotANumber) { EXPECT_TRUE(parse_fails(with("deadline_ms: 500", "deadline_ms: auto"), "simulation.deadline_ms", "expected a number")); }

TEST(ScenarioError, UnknownMissPolicy) {
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "miss_policy: drop"), "simulation.miss_policy", "unknown miss_policy 'drop' (expected hold or zero)"));
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "miss_policy: [hold]"), "simulation.miss_policy", "expected a string"));
  EXPECT_TRUE(parse_fails(with("miss_policy: zero", "mis_policy: zero"), "simulation.mis_policy", "did you mean 'miss_policy'?"));
}

// The fault plan may name only the processes this scenario has: world, sheepdog, sheep-1..4.
TEST(ScenarioError, FaultsNameUnknownSheep) {
  EXPECT_TRUE(parse_fails(kBase + "faults:\n  crashes:\n    - {process: sheep-9, at: 1.0}\n", "faults.crashes[0].process",
                          "unknown process 'sheep-9'"));
  EXPECT_TRUE(parse_fails(kBase + "faults:\n  crashes:\n    - {process: sheep-9, at: 1.0}\n", "faults.crashes[0].process",
                          "sheep-4)"));
  EXPECT_TRUE(parse_fails(kBase + "faults:\n  links:\n    - {from: sheep-5, to: any}\n", "faults.links[0].from",
                          "unknown process 'sheep-5'"));
}

TEST(ScenarioError, FaultsErrorsNameTheirField) {
  EXPECT_TRUE(parse_fails(kBase + "faults:\n  links:\n    - {to: world, loss: 1.5}\n", "faults.links[0].loss", "[0, 1]"));
  EXPECT_TRUE(parse_fails(kBase + "faults:\n  crashes:\n    - {process: world, at: 1.0}\n", "faults.crashes[0].restart_after", "required for the world"));
  EXPECT_TRUE(parse_fails(kBase + "faults:\n  partitions:\n    - {processes: [sheep-1], from: 2, to: 1}\n", "faults.partitions[0].to", "> from"));
  EXPECT_TRUE(parse_fails(kBase + "fautls: {}\n", "fautls", "did you mean 'faults'?"));
  EXPECT_TRUE(parse_fails(kBase + "faults: {seeds: 1}\n", "faults.seeds", "did you mean 'seed'?"));
}

TEST(ScenarioError, UnknownMode) { EXPECT_TRUE(parse_fails(with("mode: realtime", "mode: fast"), "simulation.mode", "unknown mode 'fast'")); }

TEST(ScenarioError, EtaOutsideUnitInterval) {
  EXPECT_TRUE(parse_fails(with("eta: 0.8", "eta: 1.5"), "control.eta", "[0, 1]"));
  EXPECT_TRUE(parse_fails(with("eta: 0.8", "eta: -0.1"), "control.eta", "[0, 1]"));
  EXPECT_NO_THROW(parse_scenario(with("eta: 0.8", "eta: 0"), "ok.yaml"));
}

TEST(ScenarioError, EtaBarNotAboveOne) {
  EXPECT_TRUE(parse_fails(with("eta_bar: 1.6", "eta_bar: 1.0"), "control.eta_bar", "> 1"));
}

class PositiveControl : public ::testing::TestWithParam<const char*> {};

// The parameter is "key: base value" as written in kBase's control section.
TEST_P(PositiveControl, NotPositive) {
  const std::string entry = GetParam();
  const std::string key = entry.substr(0, entry.find(':'));
  EXPECT_TRUE(parse_fails(with(entry, key + ": 0"), "control." + key, "> 0"));
  EXPECT_TRUE(parse_fails(with(entry, key + ": -0.1"), "control." + key, "> 0"));
}

INSTANTIATE_TEST_SUITE_P(Control, PositiveControl,
                         ::testing::Values("eps_d: 0.02", "eps_f: 0.06", "tol_position: 0.15", "tol_waypoint: 0.25"));

TEST(ScenarioError, MarginNotPositive) { EXPECT_TRUE(parse_fails(with("margin: 0.9", "margin: 0"), "map.margin", "> 0")); }

// ---- build: margin, plan, formation rules ----

TEST(ScenarioError, MarginBelowRF) { EXPECT_TRUE(build_fails(with("margin: 0.9", "margin: 0.5"), "map.margin", "R_F = 0.707107")); }

TEST(ScenarioError, StartNotWhite) {
  // An obstacle 0.5 m right of c_F(0) = (2, 2): the start cell is grey at eps = 0.9.
  EXPECT_TRUE(build_fails(with("[3.0, 4.0, 2.0, 4.0]", "[2.6, 1.0, 0.5, 2.0]"), "formation.sheep", "start cell holding c_F(0) = (2, 2)"));
}

TEST(ScenarioError, GoalNotWhite) { EXPECT_TRUE(build_fails(with("goal: [13.0, 13.0]", "goal: [14.7, 13.0]"), "goal", "goal cell holding (14.7, 13)")); }

TEST(ScenarioError, NoPath) {
  EXPECT_TRUE(build_fails(with("  - [7.0, 1.0, 1.5, 5.0]", "  - [7.0, 0.0, 0.5, 15.0]"), "goal", "no path"));
}

TEST(ScenarioError, FormationEdgeCount) {
  EXPECT_TRUE(build_fails(with(", [4, 3]]", "]"), "formation.edges", to_string(FormationRule::EdgeCount)));
}

TEST(ScenarioError, FormationBadEdge) {
  EXPECT_TRUE(build_fails(with("[4, 3]]", "[4, 4]]"), "formation.edges", to_string(FormationRule::BadEdge)));
}

TEST(ScenarioError, FormationOutDegree) {
  // 5 edges, Laman (K4 minus 2-4), but sheep 1 keeps three distances.
  EXPECT_TRUE(build_fails(with("[[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]", "[[1, 2], [1, 3], [1, 4], [2, 3], [4, 3]]"),
                          "formation.edges", to_string(FormationRule::OutDegree)));
}

TEST(ScenarioError, FormationStructure) {
  // Laman and out-degrees <= 2, but the three out-degree-1 sheep 1 -> 2 -> 3 -> 4 form no cycle.
  EXPECT_TRUE(build_fails(with("[[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]", "[[1, 2], [2, 3], [3, 4], [4, 1], [4, 2]]"),
                          "formation.edges", to_string(FormationRule::Structure)));
}

TEST(ScenarioError, FormationDegenerate) {
  // All four sheep on the line y = 1.5: the rigidity matrix loses rank.
  const std::string text = with("[2.5, 2.5]", "[2.5, 1.5]",
                                with("[2.5, 1.5]}", "[3.5, 1.5]}", with("[1.5, 2.5]", "[0.5, 1.5]")));
  EXPECT_TRUE(build_fails(text, "formation.sheep", to_string(FormationRule::Degenerate)));
}

TEST(ScenarioError, FormationTooFewAgents) {
  const std::string text = with("    - {id: 3, position: [2.5, 1.5]}\n    - {id: 4, position: [1.5, 1.5], max_speed: 1.2}\n", "",
                                with("[[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]", "[[1, 2]]"));
  EXPECT_TRUE(build_fails(text, "formation.sheep", to_string(FormationRule::TooFewAgents)));
}
