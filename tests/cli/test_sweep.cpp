// herd sweep's spec and grid without running anything: every axis parsed and checked, the cells'
// names, fault plans and scenario text, and which cells run in-process.
#include "sweep.hpp"

#include "herd/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace herd::cli {
namespace {

namespace fs = std::filesystem;

const std::string kOpenField = std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml";

std::string spec_file(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / ("herd_sweep_tests-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "name: " << name << "\nscenarios: [" << kOpenField << "]\n" << body;
  return p.string();
}

/// The message load_sweep_spec refuses the spec with ("" when it accepts it).
std::string refusal(const std::string& body) {
  try {
    load_sweep_spec(spec_file("bad", body));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpec, EveryAxisMakesAGridWithUniqueNames) {
  const SweepSpec spec = load_sweep_spec(spec_file(
      "all", "loss: [0, 0.1]\nloss_model: [bernoulli, gilbert_elliott]\ndelay_ms: [0, 50]\njitter_ms: 0\n"
             "qos: [reliable, best_effort]\nmode: [lockstep]\nstrategy: [paper, routed]\nmax_time: [20, 40]\n"
             "sheepdog.speed: [1.0, 1.5]\ncontrol.eta: 0.8\nseeds: [1, 2]\n"));
  const std::vector<SweepCell> cells = sweep_cells(spec);
  ASSERT_EQ(cells.size(), 2u * 2 * 2 * 2 * 2 * 2 * 2 * 2);
  std::set<std::string> names;
  for (const SweepCell& c : cells) names.insert(c.name);
  EXPECT_EQ(names.size(), cells.size());
  EXPECT_EQ(cells.front().name, "open_field-loss0-reliable-bernoulli-d0-paper-T20-sheepdog.speed1.0-s1");
  const std::vector<std::string> cols = sweep_axis_columns(spec);
  EXPECT_EQ(cols.back(), "control.eta");
  EXPECT_EQ(sweep_axis_values(spec, cells.back()).size(), cols.size());
}

TEST(SweepSpec, TodaysSpecKeepsTodaysRunNames) {
  const SweepSpec spec = load_sweep_spec(spec_file("old", "loss: [0, 0.3]\nqos: [reliable, best_effort]\n"));
  const std::vector<SweepCell> cells = sweep_cells(spec);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0].name, "open_field-loss0-reliable-s1");
  EXPECT_EQ(cells[3].name, "open_field-loss0.3-best_effort-s1");
  // the axes the spec does not sweep still have their column, with the scenario's value
  EXPECT_EQ(sweep_axis_values(spec, cells[0]),
            (std::vector<std::string>{"0", "0", "bernoulli", "wall", "lockstep", "paper", "300"}));
}

TEST(SweepSpec, RefusesUnknownAxesAndBadValuesNamingTheField) {
  EXPECT_NE(refusal("delay: [10]\n").find("bad.yaml: delay: unknown field 'delay'"), std::string::npos);
  EXPECT_NE(refusal("delay_ms: [-5]\n").find("delay_ms[0]: must be >= 0"), std::string::npos);
  EXPECT_NE(refusal("delay_ms: [10, 10]\n").find("delay_ms[1]: duplicate value 10"), std::string::npos);
  EXPECT_NE(refusal("delay_ms: 5\njitter_ms: [0, 10]\n").find("jitter_ms: jitter_ms 10 exceeds delay_ms 5"),
            std::string::npos);
  EXPECT_NE(refusal("strategy: [paper, sneaky]\n").find("strategy[1]: expected one of paper"), std::string::npos);
  EXPECT_NE(refusal("mode: fast\n").find("mode: expected one of lockstep, realtime"), std::string::npos);
  EXPECT_NE(refusal("loss_model: burst\n").find("loss_model: expected one of bernoulli"), std::string::npos);
  EXPECT_NE(refusal("max_time: 0\n").find("max_time: must be > 0"), std::string::npos);
  EXPECT_NE(refusal("processes: never\n").find("processes: expected auto"), std::string::npos);
  EXPECT_NE(refusal("loss: 1\nloss_model: gilbert_elliott\n").find("loss: gilbert_elliott needs"), std::string::npos);
}

TEST(SweepSpec, ScenarioKeyPathsAreCheckedAgainstTheScenariosKeys) {
  EXPECT_NE(refusal("sheepdog.sped: [1]\n").find("bad.yaml: sheepdog.sped: unknown scenario key path"),
            std::string::npos);
  // a value the scenario refuses is the spec's error, naming the value and the scenario's field
  const std::string neg = refusal("sheepdog.speed: [1.0, -1]\n");
  EXPECT_NE(neg.find("bad.yaml: sheepdog.speed: value -1 in scenario open_field: sheepdog.speed:"), std::string::npos)
      << neg;
  EXPECT_NE(refusal("max_time: 10\nsimulation.max_time: 20\n").find("sweep one of them"), std::string::npos);
  EXPECT_NE(refusal("control.eta: []\n").find("control.eta: expected a value"), std::string::npos);
}

TEST(SweepCells, FaultFreeLockstepCellsRunInProcess) {
  const SweepSpec spec =
      load_sweep_spec(spec_file("kind", "delay_ms: [0, 30]\nmode: [lockstep, realtime]\n"));
  const std::vector<SweepCell> cells = sweep_cells(spec);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_TRUE(sweep_cell_in_process(spec, cells[0]));   // delay 0, lockstep
  EXPECT_FALSE(sweep_cell_in_process(spec, cells[1]));  // realtime
  EXPECT_FALSE(sweep_cell_in_process(spec, cells[2]));  // delay 30
  SweepSpec always = spec;
  always.processes = "always";
  EXPECT_FALSE(sweep_cell_in_process(always, cells[0]));
}

TEST(SweepCells, FaultPlanCarriesTheCellsLinkRule) {
  const SweepSpec spec = load_sweep_spec(spec_file(
      "plan", "loss: [0, 0.2]\nloss_model: [bernoulli, gilbert_elliott]\nburst_length: 5\ndelay_ms: [0, 40]\n"
              "jitter_ms: [0]\nseeds: 7\n"));
  const std::vector<SweepCell> cells = sweep_cells(spec);
  EXPECT_NE(sweep_fault_yaml(spec, cells[0]).find("links: []"), std::string::npos);
  const std::string delayed = sweep_fault_yaml(spec, cells[1]);  // loss 0, bernoulli, 40 ms
  EXPECT_NE(delayed.find("{from: any, to: any, delay_ms: 40}"), std::string::npos) << delayed;
  const std::string ge = sweep_fault_yaml(spec, cells[6]);  // loss 0.2, gilbert_elliott, 0 ms
  // a bad state left with r = 1/5 and entered with p = r L / (1 - L): the mean loss is L
  EXPECT_NE(ge.find("loss: {model: gilbert_elliott, p: 0.05, r: 0.2, loss_in_bad: 1, loss_in_good: 0}"),
            std::string::npos)
      << ge;
  EXPECT_NE(ge.find("seed: 7"), std::string::npos);
  const FaultPlan plan = parse_fault_file(ge, "ge.yaml", {"world", "sheepdog", "sheep-1"});
  ASSERT_EQ(plan.links.size(), 1u);
}

TEST(SweepCells, ScenarioTextCarriesMaxTimeAndTheOverrides) {
  const SweepSpec spec = load_sweep_spec(spec_file("text", "max_time: 12.5\nsheepdog.speed: [1.5]\n"));
  const std::vector<SweepCell> cells = sweep_cells(spec);
  ASSERT_EQ(cells.size(), 1u);
  const std::optional<std::string> text = sweep_cell_scenario(spec, cells[0]);
  ASSERT_TRUE(text);
  const ScenarioDef def = parse_scenario(*text, "cell.yaml");
  EXPECT_EQ(def.simulation.max_time, 12.5);
  EXPECT_EQ(def.dog_speed, 1.5);
  const ScenarioDef original = load_scenario_file(kOpenField);
  EXPECT_EQ(def.goal, original.goal);
  EXPECT_EQ(def.control.eta, original.control.eta);
  const SweepSpec plain = load_sweep_spec(spec_file("plain", "loss: 0\n"));
  EXPECT_FALSE(sweep_cell_scenario(plain, sweep_cells(plain)[0]));
}

}  // namespace
}  // namespace herd::cli
