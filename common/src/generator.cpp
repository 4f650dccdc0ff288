// `herd generate`: lays a built formation out in an arena sized from its R_F, adds seeded baffles, writes the YAML.
#include "herd/generator.hpp"

#include "generator_layout.hpp"
#include "herd/scenario.hpp"

#include "herd/grid_map.hpp"
#include "herd/planner.hpp"
#include "herd/yaml_field.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace herd {

namespace {

// Whole decimetres (the map's 0.1 m cells) and whole millimetres (sheep positions): integers, so
// that the numbers written are exactly the numbers every later computation here used.
using gen_detail::Dm;
using gen_detail::DmRect;
using gen_detail::Layout2D;
using Mm = long long;

constexpr std::array<const char*, 2> kStructureNames{"coleader", "leader-follower"};
constexpr std::array<const char*, 3> kLayoutNames{"grid", "ring", "random"};

// Room behind c_F(0) beyond the sheepdog's 2 R_F (its start, and slack for the first positioning), metres.
constexpr double kBackRoom = 1.5;
// Shortest travel from c_F(0) to the goal, metres: long enough for several push bursts.
constexpr double kMinTravel = 10.0;
// Room beyond the map margin ahead of the goal and beside the straight path, metres.
constexpr double kSideRoom = 1.5;
// Baffles: thickness range and the random part of each opening, decimetres.
constexpr Dm kBaffleMinThickness = 5, kBaffleMaxThickness = 15, kOpeningJitter = 20;

Dm dm_up(double m) { return static_cast<Dm>(std::ceil(m * 10.0 - 1e-9)); }
double metres(Dm v) { return static_cast<double>(v) / 10.0; }

std::string fixed(double x, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}
std::string dm_text(Dm v) { return fixed(metres(v), 1); }
std::string mm_text(Mm v) { return fixed(static_cast<double>(v) / 1000.0, 3); }

const char* structure_name(Structure s) { return s == Structure::ThreeColeader ? kStructureNames[0] : kStructureNames[1]; }

Dm draw_between(std::mt19937_64& rng, Dm lo, Dm hi) {
  return lo + static_cast<Dm>(uniform_below(rng, static_cast<std::uint64_t>(hi - lo + 1)));
}

void check_options(const GenerateOptions& o) {
  if (o.sheep < 3 || o.sheep > kMaxGeneratedSheep)
    throw GenerateError("--sheep", "must be 3.." + std::to_string(kMaxGeneratedSheep) + ", got " + std::to_string(o.sheep));
  if (o.map == MapKind::Baffles && o.start != StartPlace::Open)
    throw GenerateError("--start", std::string("'") + to_string(o.start) + "' needs --map cluttered");
  if (o.obstacles < 0 || o.obstacles > kMaxGeneratedObstacles)
    throw GenerateError("--obstacles",
                        "must be 0.." + std::to_string(kMaxGeneratedObstacles) + ", got " + std::to_string(o.obstacles));
}

/// The straight run: c_F(0) 2 R_F + kBackRoom from the left edge (the sheepdog's first pbar lies
/// 2 R_F behind c_F), the goal max(kMinTravel, 2 R_F) further along x.
/// K > 0: K baffles, one per column between start and goal, each from the bottom or the top wall,
/// leaving an opening of 2 R_F + 1 to 2 R_F + 3 m of white cells at the other wall, with
/// R_F + 0.5 to 2 R_F + 1 m of white cells between one grown baffle and the next: the path weaves,
/// and a path always exists.
Layout2D lay_out(double R_F, int k, std::mt19937_64& rng) {
  Layout2D g;
  g.eps = dm_up(R_F + 1e-6);  // strictly above R_F, so no rounding puts R_F over the written margin
  const Dm two_r = dm_up(2.0 * R_F);
  const Dm room = dm_up(2.0 * R_F + 1.0);
  g.start_x = dm_up(2.0 * R_F + kBackRoom);
  const Dm travel = std::max(dm_up(kMinTravel), two_r);
  const Dm ahead = g.eps + dm_up(kSideRoom);
  if (k == 0) {
    g.ly = 2 * (g.eps + dm_up(kSideRoom));
    g.goal_x = g.start_x + travel;
  } else {
    const Dm pitch = kBaffleMaxThickness + 2 * g.eps + room;
    const Dm first = g.start_x + 10;  // the first grown baffle starts 1 m past c_F(0)
    g.ly = 2 * (2 * g.eps + room + kOpeningJitter);
    for (int b = 0; b < k; ++b) {
      const Dm thickness = draw_between(rng, kBaffleMinThickness, kBaffleMaxThickness);
      const Dm x = first + b * pitch + g.eps + draw_between(rng, 0, room / 2);
      const Dm opening = room + draw_between(rng, 0, kOpeningJitter);
      const Dm height = g.ly - 2 * g.eps - opening;
      const bool from_bottom = uniform_below(rng, 2) == 0;
      g.obstacles.push_back({x, from_bottom ? 0 : g.ly - height, thickness, height});
    }
    g.goal_x = std::max(g.start_x + travel, first + k * pitch);
  }
  g.lx = g.goal_x + ahead;
  g.start_y = g.goal_y = g.dog_y = g.ly / 2;
  g.dog_x = 5;  // 0.5 m from the left edge, behind the first pbar
  return g;
}

double path_length_m(const Layout2D& g, const std::vector<Vec2>& sheep) {
  std::vector<Rect> obstacles;
  for (const DmRect& o : g.obstacles) obstacles.push_back({metres(o.x), metres(o.y), metres(o.l), metres(o.w)});
  const GridMap map(Rect{0.0, 0.0, metres(g.lx), metres(g.ly)}, obstacles, metres(g.eps));
  try {
    return make_plan(map, centroid(sheep), Vec2(metres(g.goal_x), metres(g.goal_y))).path_length_m;
  } catch (const PlanError& e) {
    throw std::logic_error(std::string("generate_scenario: the layout has no plan: ") + e.what());
  }
}

std::string scenario_name(const GenerateOptions& o) {
  std::string name = std::string("gen_") + to_string(o.layout) + "_" + structure_name(o.structure) + "_" +
                     std::to_string(o.sheep);
  std::replace(name.begin(), name.end(), '-', '_');
  if (o.obstacles > 0) name += "_k" + std::to_string(o.obstacles);
  if (o.map == MapKind::Cluttered) name += std::string("_cluttered_") + to_string(o.start);
  if (o.obstacles > 0 || o.layout == Layout::Random || o.map == MapKind::Cluttered)
    name += "_s" + std::to_string(o.seed);
  return name;
}

// Numbers go in as preformatted text so that their precision is fixed; yaml-cpp writes them plain.
void emit_pair(YAML::Emitter& out, const std::string& a, const std::string& b) {
  out << YAML::Flow << YAML::BeginSeq << a << b << YAML::EndSeq;
}

struct Emitted {
  const GenerateOptions& options;
  const Layout2D& g;
  const std::vector<Mm>& x_mm;
  const std::vector<Mm>& y_mm;
  const std::vector<std::pair<int, int>>& edges;
  double R_F;
  double path_m;
  Dm max_time_s;
};

std::string header(const Emitted& e) {
  const GenerateOptions& o = e.options;
  return "Generated by: " + generate_command(o) + "\n" + std::to_string(o.sheep) + " sheep, " +
         to_string(o.structure) + ", " + to_string(o.layout) + " layout, " + std::to_string(o.obstacles) +
         " obstacles; R_F = " + fixed(e.R_F, 3) + " m, eps = " + dm_text(e.g.eps) + " m, A* path " +
         fixed(e.path_m, 2) + " m.\nThe same command writes the same bytes; see README \"Generating formations\".";
}

std::string emit(const Emitted& e) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::Comment(header(e));
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << scenario_name(e.options);
  out << YAML::Key << "arena" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "origin" << YAML::Value;
  emit_pair(out, "0.0", "0.0");
  out << YAML::Key << "size" << YAML::Value;
  emit_pair(out, dm_text(e.g.lx), dm_text(e.g.ly));
  out << YAML::EndMap;
  if (!e.g.obstacles.empty()) {
    out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
    for (const DmRect& r : e.g.obstacles)
      out << YAML::Flow << YAML::BeginSeq << dm_text(r.x) << dm_text(r.y) << dm_text(r.l) << dm_text(r.w) << YAML::EndSeq;
    out << YAML::EndSeq;
  }
  out << YAML::Key << "formation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "sheep" << YAML::Value << YAML::BeginSeq;
  for (std::size_t k = 0; k < e.x_mm.size(); ++k) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << static_cast<int>(k + 1);
    out << YAML::Key << "position" << YAML::Value;
    emit_pair(out, mm_text(e.x_mm[k]), mm_text(e.y_mm[k]));
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "edges" << YAML::Value << YAML::BeginSeq;
  for (const auto& [i, j] : e.edges) out << YAML::Flow << YAML::BeginSeq << i << j << YAML::EndSeq;
  out << YAML::EndSeq;
  out << YAML::Key << "max_speed" << YAML::Value << "1.0";
  out << YAML::EndMap;
  out << YAML::Key << "sheepdog" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "position" << YAML::Value;
  emit_pair(out, dm_text(e.g.dog_x), dm_text(e.g.dog_y));
  out << YAML::Key << "speed" << YAML::Value << "1.0" << YAML::EndMap;
  out << YAML::Key << "goal" << YAML::Value;
  emit_pair(out, dm_text(e.g.goal_x), dm_text(e.g.goal_y));
  out << YAML::Key << "map" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "margin" << YAML::Value
      << dm_text(e.g.eps) << YAML::EndMap;
  out << YAML::Key << "simulation" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "dt" << YAML::Value << "0.01";
  out << YAML::Key << "max_time" << YAML::Value << std::to_string(e.max_time_s);
  out << YAML::Key << "mode" << YAML::Value << "lockstep" << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// A cluttered map: draws until the scenario passes every check of herd check (bounded tries).
std::string generate_cluttered(const GenerateOptions& o, const BuiltFormation& f, std::vector<Mm> rel_x,
                               std::vector<Mm> rel_y, double R_F, std::mt19937_64& rng) {
  // c_F(0) at the start point exactly (to the millimetre), half a cell off the grid lines.
  Mm cx = 0, cy = 0;
  for (std::size_t k = 0; k < rel_x.size(); ++k) cx += rel_x[k], cy += rel_y[k];
  cx = cx / static_cast<Mm>(rel_x.size()) - 50;
  cy = cy / static_cast<Mm>(rel_y.size()) - 50;
  for (std::size_t k = 0; k < rel_x.size(); ++k) rel_x[k] -= cx, rel_y[k] -= cy;
  for (int attempt = 0; attempt < 400; ++attempt) {
    const Layout2D g = gen_detail::lay_out_cluttered(R_F, o, rng);
    std::vector<Mm> x_mm, y_mm;
    std::vector<Vec2> sheep;
    for (std::size_t k = 0; k < rel_x.size(); ++k) {
      x_mm.push_back(rel_x[k] + 100 * g.start_x);
      y_mm.push_back(rel_y[k] + 100 * g.start_y);
      sheep.emplace_back(static_cast<double>(x_mm.back()) / 1000.0, static_cast<double>(y_mm.back()) / 1000.0);
    }
    try {
      const double path_m = path_length_m(g, sheep);
      const Dm max_time_s = 10 * static_cast<Dm>(std::ceil((60.0 + 6.0 * path_m) / 10.0));
      const std::string text = emit(Emitted{o, g, x_mm, y_mm, f.edges, R_F, path_m, max_time_s});
      build_scenario(parse_scenario(text, "generated"));
      return text;
    } catch (const std::exception&) {
      // Start or goal not white, no path, a sheep or the sheepdog in an obstacle: draw again.
    }
  }
  throw GenerateError("--start", "no valid cluttered map in 400 draws for a formation of R_F = " + fixed(R_F, 2) +
                                     " m: ask for fewer obstacles");
}

}  // namespace

Structure parse_structure(const std::string& name) {
  if (name == kStructureNames[0]) return Structure::ThreeColeader;
  if (name == kStructureNames[1]) return Structure::LeaderFollower;
  throw GenerateError("--structure", "unknown structure '" + name + "'" +
                                         yaml_field::suggestion(name, kStructureNames, "expected"));
}

Layout parse_layout(const std::string& name) {
  for (Layout l : {Layout::Grid, Layout::Ring, Layout::Random})
    if (name == to_string(l)) return l;
  throw GenerateError("--layout", "unknown layout '" + name + "'" + yaml_field::suggestion(name, kLayoutNames, "expected"));
}

std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, seed);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw GenerateError("--seed", "must be a whole number 0..18446744073709551615, got '" + text + "'");
  return seed;
}

std::string generate_command(const GenerateOptions& o) {
  return "herd generate --sheep " + std::to_string(o.sheep) + " --structure " + structure_name(o.structure) +
         " --layout " + to_string(o.layout) + " --obstacles " + std::to_string(o.obstacles) + " --seed " +
         std::to_string(o.seed) +
         (o.map == MapKind::Cluttered ? std::string(" --map cluttered --start ") + to_string(o.start) : std::string());
}

std::string generate_scenario(const GenerateOptions& o) {
  check_options(o);
  // Two streams, so that adding obstacles does not move the sheep of a random layout.
  std::mt19937_64 layout_rng(o.seed);
  std::mt19937_64 obstacle_rng(o.seed ^ 0x9E3779B97F4A7C15ULL);
  const BuiltFormation f = build_formation(o.sheep, o.structure, o.layout, layout_rng);

  std::vector<Mm> rel_x, rel_y;
  std::vector<Vec2> rel;
  for (const Vec2& p : f.positions) {
    rel_x.push_back(std::llround(p.x() * 1000.0));
    rel_y.push_back(std::llround(p.y() * 1000.0));
    rel.emplace_back(static_cast<double>(rel_x.back()) / 1000.0, static_cast<double>(rel_y.back()) / 1000.0);
  }
  const double R_F = min_enclosing_circle(rel).radius;
  if (o.map == MapKind::Cluttered) return generate_cluttered(o, f, rel_x, rel_y, R_F, obstacle_rng);
  const Layout2D g = lay_out(R_F, o.obstacles, obstacle_rng);
  if (metres(g.lx) * metres(g.ly) > kMaxGeneratedArenaM2)
    throw GenerateError(o.obstacles > 0 ? "--obstacles" : "--sheep",
                        std::to_string(o.obstacles) + " obstacles around a formation of R_F = " + fixed(R_F, 2) +
                            " m need an arena of " + dm_text(g.lx) + " x " + dm_text(g.ly) + " m, more than " +
                            fixed(kMaxGeneratedArenaM2, 0) + " m^2: ask for fewer obstacles or sheep");

  std::vector<Mm> x_mm, y_mm;
  std::vector<Vec2> sheep;
  for (std::size_t k = 0; k < rel.size(); ++k) {
    x_mm.push_back(rel_x[k] + 100 * g.start_x);
    y_mm.push_back(rel_y[k] + 100 * g.start_y);
    sheep.emplace_back(static_cast<double>(x_mm.back()) / 1000.0, static_cast<double>(y_mm.back()) / 1000.0);
  }
  const double path_m = path_length_m(g, sheep);
  // Time to goal is about three times the path length at 1 m/s (README); twice that, and a minute.
  const Dm max_time_s = 10 * static_cast<Dm>(std::ceil((60.0 + 6.0 * path_m) / 10.0));
  return emit(Emitted{o, g, x_mm, y_mm, f.edges, R_F, path_m, max_time_s});
}

}  // namespace herd
