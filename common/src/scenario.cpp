// Scenario files: strict YAML parsing that names the file and field of every mistake, then the formation/map/plan checks.
#include "herd/scenario.hpp"

#include "herd/file_keys.hpp"
#include "herd/strategy_registry.hpp"
#include "herd/yaml_field.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>

namespace herd {

namespace {

using namespace yaml_field;

bool inside_interior(const Rect& r, const Vec2& p) {
  return p.x() > r.x + kTol && p.x() < r.x + r.l - kTol && p.y() > r.y + kTol && p.y() < r.y + r.w - kTol;
}

// Agents and the goal must start somewhere they could stand: in the arena, not inside an obstacle.
Vec2 read_place(const Field& f, const Rect& arena, const std::vector<Rect>& obstacles) {
  const Vec2 p = f.vec2();
  f.check(arena.contains(p), fmt(p) + " is outside the arena");
  for (std::size_t k = 0; k < obstacles.size(); ++k)
    f.check(!inside_interior(obstacles[k], p), fmt(p) + " lies inside obstacles[" + std::to_string(k) + "]");
  return p;
}

Rect read_arena(const Field& f) {
  f.check_keys(file_keys("arena"));
  const Vec2 origin = f.require("origin").grid_vec2();
  const Field size_f = f.require("size");
  const Vec2 size = size_f.grid_vec2();
  size_f.check(size.x() > 0.0 && size.y() > 0.0, "length and width must be > 0, got " + fmt(size));
  return Rect{origin.x(), origin.y(), size.x(), size.y()};
}

Rect read_obstacle(const Field& f, const Rect& arena) {
  const std::vector<Field> v = f.items(4, "[x, y, length, width]");
  const Rect r{v[0].number(), v[1].number(), v[2].number(), v[3].number()};
  f.check(r.l > 0.0 && r.w > 0.0, "length and width must be > 0, got " + fmt(r.l) + " x " + fmt(r.w));
  f.check(on_grid(r.x) && on_grid(r.y) && on_grid(r.l) && on_grid(r.w),
          "[" + fmt(r.x) + ", " + fmt(r.y) + ", " + fmt(r.l) + ", " + fmt(r.w) + "] is not on the " +
              fmt(kCellSize) + " m grid");
  f.check(r.x >= arena.x - kTol && r.y >= arena.y - kTol && r.x + r.l <= arena.x + arena.l + kTol &&
              r.y + r.w <= arena.y + arena.w + kTol,
          "the obstacle leaves the arena " + fmt(Vec2(arena.x, arena.y)) + " to " +
              fmt(Vec2(arena.x + arena.l, arena.y + arena.w)));
  return r;
}

// The name becomes part of a path (the default run directory runs/NAME-STAMP) and of log lines:
// letters, digits, '-', '_' and '.' only, so that it never means anything to a shell or a path.
std::string read_name(const Field& f) {
  const std::string name = f.text();
  f.check(!name.empty(), "must not be empty");
  const auto bad = std::find_if(name.begin(), name.end(), [](unsigned char c) {
    return !(std::isalnum(c) || c == '-' || c == '_' || c == '.');
  });
  if (bad != name.end())
    f.fail("'" + name + "' holds the character '" + std::string(1, *bad) +
           "': a name may hold only letters, digits, '-', '_' and '.'");
  return name;
}

// A name the registry knows; anything else names the field and lists the known ones.
std::string registered(const Field& f, const std::vector<std::string>& known, const char* what) {
  const std::string name = f.text();
  f.check(std::find(known.begin(), known.end(), name) != known.end(),
          std::string("unknown ") + what + " '" + name + "' (known: " + join_names(known) + ")");
  return name;
}

void read_formation(const Field& f, ScenarioDef& def) {
  f.check_keys(file_keys("formation"));
  if (auto l = f.optional("law")) def.sheep_law = registered(*l, sheep_law_names(), "law");
  if (auto s = f.optional("max_speed")) def.sheep_max_speed = s->positive();

  const Field sheep_f = f.require("sheep");
  const std::vector<Field> sheep = sheep_f.items();
  for (std::size_t k = 0; k < sheep.size(); ++k) {
    sheep[k].check_keys(file_keys("formation.sheep[]"));
    SheepDef s;
    const Field id_f = sheep[k].require("id");
    s.id = id_f.integer();
    for (std::size_t m = 0; m < k; ++m)
      id_f.check(def.sheep[m].id != s.id, "duplicate id " + std::to_string(s.id) + " (also formation.sheep[" +
                                              std::to_string(m) + "])");
    s.position = read_place(sheep[k].require("position"), def.arena, def.obstacles);
    if (auto v = sheep[k].optional("max_speed")) s.max_speed = v->positive();
    def.sheep.push_back(s);
  }
  // Ids are unique by now, so ids that are not exactly 1..N always leave some k in 1..N unused.
  const int n = static_cast<int>(def.sheep.size());
  std::string got;
  for (const SheepDef& s : def.sheep) got += (got.empty() ? "" : ", ") + std::to_string(s.id);
  for (int k = 1; k <= n; ++k) {
    const bool present = std::any_of(def.sheep.begin(), def.sheep.end(), [&](const SheepDef& s) { return s.id == k; });
    sheep_f.check(present, "ids must be exactly 1.." + std::to_string(n) + " (MODEL.md section 2): id " +
                               std::to_string(k) + " is missing (got " + got + ")");
  }

  for (const Field& e : f.require("edges").items()) {
    const std::vector<Field> ij = e.items(2, "[i, j]");
    const std::pair<int, int> edge{ij[0].integer(), ij[1].integer()};
    for (int id : {edge.first, edge.second})
      e.check(id >= 1 && id <= n, "edge " + std::to_string(edge.first) + " -> " + std::to_string(edge.second) +
                                      " names unknown sheep id " + std::to_string(id));
    def.edges.push_back(edge);
  }
}

void read_control(const Field& f, ControlParams& c) {
  f.check_keys(file_keys("control"));
  if (auto v = f.optional("eta")) {
    c.eta = v->number();
    v->check(c.eta >= 0.0 && c.eta <= 1.0, "must lie in [0, 1], got " + fmt(c.eta));
  }
  if (auto v = f.optional("eta_bar")) {
    c.eta_bar = v->number();
    v->check(c.eta_bar > 1.0, "must be > 1 (the sheepdog must be drawn to the formation), got " + fmt(c.eta_bar));
  }
  for (auto [key, value] : {std::pair<const char*, double*>{"eps_d", &c.eps_d}, {"eps_f", &c.eps_f},
                            {"tol_position", &c.tol_position}, {"tol_waypoint", &c.tol_waypoint}})
    if (auto v = f.optional(key)) *value = v->positive();
}

void read_simulation(const Field& f, SimulationParams& s) {
  f.check_keys(file_keys("simulation"));
  if (auto v = f.optional("dt")) s.dt = v->positive();
  if (auto v = f.optional("max_time")) s.max_time = v->positive();
  if (auto v = f.optional("deadline_ms")) s.deadline_ms = v->positive();
  if (auto v = f.optional("mode")) {
    const std::string mode = v->text();
    const TimeMode modes[] = {TimeMode::Lockstep, TimeMode::Realtime};
    const auto it = std::find_if(std::begin(modes), std::end(modes), [&](TimeMode m) { return mode == to_string(m); });
    v->check(it != std::end(modes), "unknown mode '" + mode + "' (expected lockstep or realtime)");
    s.mode = *it;
  }
  if (auto v = f.optional("checkpoint_s")) {
    s.checkpoint_s = v->positive();
    v->check(s.checkpoint_s >= s.dt, "must be >= dt (" + fmt(s.dt) + " s): at most one checkpoint a tick, got " + fmt(s.checkpoint_s));
  }
  if (auto v = f.optional("miss_policy")) {
    const std::string policy = v->text();
    const MissPolicy policies[] = {MissPolicy::Hold, MissPolicy::Zero};
    const auto it = std::find_if(std::begin(policies), std::end(policies),
                                 [&](MissPolicy p) { return policy == to_string(p); });
    v->check(it != std::end(policies), "unknown miss_policy '" + policy + "' (expected hold or zero)");
    s.miss_policy = *it;
  }
}

}  // namespace

const char* to_string(TimeMode m) {
  switch (m) {
    case TimeMode::Lockstep: return "lockstep";
    case TimeMode::Realtime: return "realtime";
  }
  return "?";
}

const char* to_string(MissPolicy p) {
  switch (p) {
    case MissPolicy::Hold: return "hold";
    case MissPolicy::Zero: return "zero";
  }
  return "?";
}

double ScenarioDef::max_speed_of(int sheep_id) const {
  for (const SheepDef& s : sheep)
    if (s.id == sheep_id) return s.max_speed.value_or(sheep_max_speed);
  throw std::out_of_range("no sheep with id " + std::to_string(sheep_id));
}

ScenarioError::ScenarioError(std::string file, std::string field, std::string problem)
    : std::runtime_error([&] {
        // what() is one line so that logs and terminals keep one message per error.
        std::string s = file + ": " + field + ": " + problem;
        std::replace(s.begin(), s.end(), '\n', ' ');
        return s;
      }()),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

ScenarioDef parse_scenario(const std::string& yaml_text, const std::string& source) {
  const YAML::Node top = load_document(yaml_text, source);
  const Field root(top, "", source);
  if (!top.IsMap()) throw ScenarioError(source, "(top level)", "expected a map, got " + root.describe());
  root.check_keys(file_keys("scenario"));

  ScenarioDef def;
  def.source = source;
  def.name = read_name(root.require("name"));
  def.arena = read_arena(root.require("arena"));
  if (auto obs = root.optional("obstacles"))
    for (const Field& o : obs->items()) def.obstacles.push_back(read_obstacle(o, def.arena));
  read_formation(root.require("formation"), def);

  const Field dog = root.require("sheepdog");
  dog.check_keys(file_keys("sheepdog"));
  def.dog_position = read_place(dog.require("position"), def.arena, def.obstacles);
  if (auto v = dog.optional("speed")) def.dog_speed = v->positive();
  if (auto v = dog.optional("strategy")) def.dog_strategy = registered(*v, sheepdog_strategy_names(), "strategy");

  def.goal = read_place(root.require("goal"), def.arena, def.obstacles);
  if (auto c = root.optional("control")) read_control(*c, def.control);
  if (auto m = root.optional("map")) {
    m->check_keys(file_keys("map"));
    if (auto v = m->optional("margin")) def.margin = v->positive();
  }
  if (auto s = root.optional("simulation")) read_simulation(*s, def.simulation);
  // After the formation: the sheep decide which process names the plan may use.
  if (auto f = root.optional("faults")) def.faults = read_faults(*f, process_names(static_cast<int>(def.sheep.size())));
  return def;
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path, "(file)", std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw ScenarioError(path, "(file)", "cannot read the file");
  return text.str();
}

ScenarioDef load_scenario_file(const std::string& path) { return parse_scenario(read_text_file(path), path); }

FaultPlan load_fault_file(const std::string& path, const std::vector<std::string>& processes) {
  return parse_fault_file(read_text_file(path), path, processes);
}

Scenario build_scenario(ScenarioDef def) {
  const std::string& file = def.source;
  std::vector<int> ids;
  std::vector<Vec2> positions;
  for (const SheepDef& s : def.sheep) {
    ids.push_back(s.id);
    positions.push_back(s.position);
  }

  std::optional<Formation> formation;
  try {
    formation = make_formation(ids, positions, def.edges);
  } catch (const FormationError& e) {
    // Degenerate and TooFewAgents are about where and how many sheep there are; the rest about the graph.
    const bool about_sheep = e.rule() == FormationRule::Degenerate || e.rule() == FormationRule::TooFewAgents;
    throw ScenarioError(file, about_sheep ? "formation.sheep" : "formation.edges",
                        std::string("breaks the ") + to_string(e.rule()) + " rule: " + e.what());
  }
  const double R_F = formation->R_F;

  // Default eps: R_F rounded up to whole cells; the slack keeps an R_F of exactly 0.8 m at 0.8 m.
  const double cells_per_metre = std::round(1.0 / kCellSize);
  const double eps = def.margin ? *def.margin : std::ceil((R_F - kTol) * cells_per_metre) / cells_per_metre;
  if (eps < R_F - kTol)
    throw ScenarioError(file, "map.margin",
                        "margin " + fmt(eps) + " m is smaller than R_F = " + fmt(R_F) + " m (MODEL.md: eps >= R_F)");

  GridMap map(def.arena, def.obstacles, eps);
  Vec2 c_F0 = Vec2::Zero();
  for (const Vec2& p : positions) c_F0 += p;
  c_F0 /= static_cast<double>(positions.size());

  std::optional<Plan> plan;
  try {
    plan = make_plan(map, c_F0, def.goal);
  } catch (const PlanError& e) {
    const std::string at_eps = " at eps = " + fmt(eps) + " m: " + e.what();
    switch (e.failure()) {
      case PlanFailure::StartNotWhite:
        throw ScenarioError(file, "formation.sheep", "the start cell holding c_F(0) = " + fmt(c_F0) + " is not white" + at_eps);
      case PlanFailure::GoalNotWhite:
        throw ScenarioError(file, "goal", "the goal cell holding " + fmt(def.goal) + " is not white" + at_eps);
      case PlanFailure::NoPath:
        throw ScenarioError(file, "goal",
                            "no path over white cells from c_F(0) = " + fmt(c_F0) + " to " + fmt(def.goal) + at_eps);
    }
    throw;
  }

  return Scenario{std::move(def), std::move(*formation), eps, std::move(map), std::move(*plan), c_F0};
}

std::string with_dog_strategy(const std::string& yaml_text, const std::string& source, const std::string& strategy) {
  YAML::Node top = load_document(yaml_text, source);
  if (!top.IsMap() || !top["sheepdog"] || !top["sheepdog"].IsMap())
    throw ScenarioError(source, "sheepdog", "expected a map holding the sheepdog");
  top["sheepdog"]["strategy"] = strategy;
  YAML::Emitter out;
  out << top;
  return std::string(out.c_str()) + "\n";
}

std::string with_scenario_values(const std::string& yaml_text, const std::string& source,
                                 const std::vector<std::pair<std::string, std::string>>& values) {
  YAML::Node top = load_document(yaml_text, source);
  if (!top.IsMap()) throw ScenarioError(source, "(file)", "expected a map holding a scenario");
  for (const auto& [path, value] : values) {
    YAML::Node node = top;  // YAML::Node is a handle: reset() moves it down without touching the tree
    std::size_t start = 0;
    for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
      const std::string key = path.substr(start, dot - start);
      if (!node[key]) node[key] = YAML::Node(YAML::NodeType::Map);
      if (!node[key].IsMap()) throw ScenarioError(source, path.substr(0, dot), "expected a map");
      node.reset(node[key]);
      start = dot + 1;
    }
    node[path.substr(start)] = YAML::Load(value);
  }
  YAML::Emitter out;
  out << top;
  return std::string(out.c_str()) + "\n";
}

Scenario load_scenario(const std::string& path) { return build_scenario(load_scenario_file(path)); }

}  // namespace herd
