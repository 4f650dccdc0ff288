// `herd generate --map cluttered`: random rectangles of several shapes, and where the formation starts.
#include "generator_layout.hpp"

#include "herd/formation_builder.hpp"

#include <algorithm>
#include <cmath>

namespace herd {

const char* to_string(MapKind m) { return m == MapKind::Cluttered ? "cluttered" : "baffles"; }

const char* to_string(StartPlace s) {
  switch (s) {
    case StartPlace::Open: return "open";
    case StartPlace::Wall: return "wall";
    case StartPlace::Corner: return "corner";
    case StartPlace::Anywhere: return "anywhere";
  }
  return "?";
}

MapKind parse_map(const std::string& name) {
  for (MapKind m : {MapKind::Baffles, MapKind::Cluttered})
    if (name == to_string(m)) return m;
  throw GenerateError("--map", "unknown map '" + name + "' (expected baffles or cluttered)");
}

StartPlace parse_start(const std::string& name) {
  for (StartPlace s : {StartPlace::Open, StartPlace::Wall, StartPlace::Corner, StartPlace::Anywhere})
    if (name == to_string(s)) return s;
  throw GenerateError("--start", "unknown start '" + name + "' (expected open, wall, corner or anywhere)");
}

namespace gen_detail {
namespace {

Dm between(std::mt19937_64& rng, Dm lo, Dm hi) {
  return lo + static_cast<Dm>(uniform_below(rng, static_cast<std::uint64_t>(hi - lo + 1)));
}

// Bars (long and thin, either way round), blocks and small squares.
DmRect draw_rect(std::mt19937_64& rng, Dm lx, Dm ly) {
  Dm l = 0, w = 0;
  switch (uniform_below(rng, 3)) {
    case 0: l = between(rng, 20, 80), w = between(rng, 3, 6); break;
    case 1: l = between(rng, 10, 30), w = between(rng, 10, 30); break;
    default: l = w = between(rng, 5, 15); break;
  }
  if (uniform_below(rng, 2)) std::swap(l, w);
  return {between(rng, 0, lx - l), between(rng, 0, ly - w), l, w};
}

// c_F(0) in decimetres: off the edges by eps plus up to 0.4 m at a wall or in a corner.
void place_start(std::mt19937_64& rng, StartPlace where, Layout2D& g) {
  const Dm lo = g.eps + 1;  // the first white cell beside the margin
  g.start_x = between(rng, lo, g.lx - lo - 1);
  g.start_y = between(rng, lo, g.ly - lo - 1);
  const Dm off = lo + between(rng, 0, 4);
  const auto side = uniform_below(rng, 4);
  if (where == StartPlace::Wall) {
    if (side == 0) g.start_x = off;
    if (side == 1) g.start_x = g.lx - off - 1;
    if (side == 2) g.start_y = off;
    if (side == 3) g.start_y = g.ly - off - 1;
  } else if (where == StartPlace::Corner) {
    g.start_x = (side & 1) ? g.lx - off - 1 : off;
    g.start_y = (side & 2) ? g.ly - (lo + between(rng, 0, 4)) - 1 : lo + between(rng, 0, 4);
  }
}

}  // namespace

Layout2D lay_out_cluttered(double R_F, const GenerateOptions& o, std::mt19937_64& rng) {
  Layout2D g;
  g.eps = static_cast<Dm>(std::ceil((R_F + 1e-6) * 10.0 - 1e-9));
  g.lx = between(rng, 160, 240);
  g.ly = between(rng, 160, 240);
  place_start(rng, o.start, g);
  // The goal at least half the arena's diagonal away; the sheepdog outside 2 R_F + 1 m.
  const double diag = std::hypot(static_cast<double>(g.lx), static_cast<double>(g.ly));
  const Dm lo = g.eps + 5;
  do {
    g.goal_x = between(rng, lo, g.lx - lo);
    g.goal_y = between(rng, lo, g.ly - lo);
  } while (std::hypot(double(g.goal_x - g.start_x), double(g.goal_y - g.start_y)) < 0.5 * diag);
  do {
    g.dog_x = between(rng, 3, g.lx - 3);
    g.dog_y = between(rng, 3, g.ly - 3);
  } while (std::hypot(double(g.dog_x - g.start_x), double(g.dog_y - g.start_y)) < 20.0 * R_F + 10.0);
  const int k = o.obstacles > 0 ? o.obstacles : static_cast<int>(between(rng, 2, 7));
  for (int b = 0; b < k; ++b) g.obstacles.push_back(draw_rect(rng, g.lx, g.ly));
  return g;
}

}  // namespace gen_detail
}  // namespace herd
