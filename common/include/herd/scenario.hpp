// Scenario files (YAML): strict parsing into a ScenarioDef, then validation into a ready Scenario.
#pragma once

#include "herd/fault_plan.hpp"
#include "herd/formation.hpp"
#include "herd/grid_map.hpp"
#include "herd/laws.hpp"
#include "herd/planner.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace herd {

enum class TimeMode { Lockstep, Realtime };

const char* to_string(TimeMode m);

/// Lockstep: what a missing command turns into.
enum class MissPolicy { Hold, Zero };  ///< hold the previous command (default), or stop the agent

const char* to_string(MissPolicy p);

struct SheepDef {
  int id = 0;
  Vec2 position{0.0, 0.0};        ///< initial position, metres
  std::optional<double> max_speed;  ///< m/s; falls back to formation.max_speed
};

struct SimulationParams {
  double dt = 0.01;                    ///< integration step, seconds
  double max_time = 300.0;             ///< simulated seconds before the run counts as failed
  TimeMode mode = TimeMode::Lockstep;  ///< how the world paces its ticks
  /// Lockstep: how long the world waits for a command, ms. nullopt: adaptive, a bounded multiple
  /// of the measured round trip (see herd::AdaptiveDeadline).
  std::optional<double> deadline_ms;
  MissPolicy miss_policy = MissPolicy::Hold;
  /// The world writes a checkpoint (RUN_DIR/checkpoint.json) every this many simulated seconds,
  /// rounded to whole ticks; >= dt.
  double checkpoint_s = 1.0;
};

/// Everything a scenario file says, after parsing and before the formation/map/plan checks.
struct ScenarioDef {
  std::string source;              ///< file the scenario came from (for messages)
  std::string name;
  Rect arena;                      ///< arena: {origin, size}
  std::vector<Rect> obstacles;     ///< [x, y, length, width]
  std::vector<SheepDef> sheep;
  std::vector<std::pair<int, int>> edges;  ///< i -> j
  double sheep_max_speed = 1.0;    ///< formation.max_speed, m/s
  Vec2 dog_position{0.0, 0.0};     ///< sheepdog.position, metres
  double dog_speed = 1.0;          ///< sheepdog.speed, the gain k and its maximum speed, m/s
  std::string dog_strategy = "paper";  ///< sheepdog.strategy, a name in the strategy registry
  std::string sheep_law = "paper";     ///< formation.law, a name in the sheep law registry
  Vec2 goal{0.0, 0.0};             ///< c_FF, metres
  ControlParams control;
  std::optional<double> margin;    ///< map.margin (eps); default R_F rounded up to 0.1 m
  SimulationParams simulation;
  FaultPlan faults;                ///< the `faults:` section (empty when absent)

  double max_speed_of(int sheep_id) const;
};

/// One clear message about one field of one file. what() = "FILE: FIELD: PROBLEM".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string field, std::string problem);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, field_, problem_;
};

/// Parses YAML text; unknown keys, missing required keys, wrong types, off-grid or out-of-arena
/// obstacles, duplicate sheep ids, edges to unknown ids, dt <= 0 ... throw ScenarioError.
ScenarioDef parse_scenario(const std::string& yaml_text, const std::string& source);

/// The whole text of a file; an unreadable one throws ScenarioError with field "(file)".
std::string read_text_file(const std::string& path);

/// Reads and parses a file; an unreadable file throws ScenarioError with field "(file)".
ScenarioDef load_scenario_file(const std::string& path);

/// read_text_file + parse_fault_file.
FaultPlan load_fault_file(const std::string& path, const std::vector<std::string>& processes);

/// A validated scenario: the formation, the map and the sheepdog's plan.
struct Scenario {
  ScenarioDef def;
  Formation formation;
  double eps = 0.0;  ///< map margin actually used, metres
  GridMap map;
  Plan plan;
  Vec2 c_F0{0.0, 0.0};  ///< initial centroid
};

/// Validates the formation (field "formation.edges" / "formation.sheep"), the margin
/// ("map.margin" >= R_F), start and goal cells and the path ("goal" / "formation.sheep").
/// Throws ScenarioError.
Scenario build_scenario(ScenarioDef def);

/// The scenario's text with `sheepdog.strategy` set to `strategy` (what herd run --strategy gives the world).
/// Throws ScenarioError for text that is not a scenario map.
std::string with_dog_strategy(const std::string& yaml_text, const std::string& source, const std::string& strategy);

/// The scenario's text with each dotted key path set to a value given as YAML text
/// (`{"sheepdog.speed", "1.5"}`); a missing section is added. Throws ScenarioError for text that
/// is not a scenario map, or a path through a value that is not a map.
std::string with_scenario_values(const std::string& yaml_text, const std::string& source,
                                 const std::vector<std::pair<std::string, std::string>>& values);

/// load_scenario_file + build_scenario.
Scenario load_scenario(const std::string& path);

}  // namespace herd
