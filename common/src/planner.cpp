// A* over the white cells (MODEL.md section 5) and the waypoint loop that thins its path (section 6).
#include "herd/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <tuple>

namespace herd {

namespace {

const double kSqrt2 = std::sqrt(2.0);

struct Move {
  int di, dj;
};
// Fixed order: with the insertion counter it makes the search, and so the path, deterministic.
constexpr Move kMoves[8] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};

double heuristic(CellIndex a, CellIndex b) {
  return kCellSize * std::hypot(static_cast<double>(a.i - b.i), static_cast<double>(a.j - b.j));
}

// A diagonal may not squeeze past a corner: both cells it cuts past must be white.
bool move_allowed(const GridMap& map, CellIndex from, Move m) {
  const CellIndex to{from.i + m.di, from.j + m.dj};
  if (!map.is_white(to)) return false;
  if (m.di == 0 || m.dj == 0) return true;
  return map.is_white({from.i + m.di, from.j}) && map.is_white({from.i, from.j + m.dj});
}

std::string describe_cell(const GridMap& map, const char* role, CellIndex c) {
  std::ostringstream os;
  os << role << " cell (" << c.i << ", " << c.j << ")";
  if (map.in_range(c)) {
    const Vec2 p = map.centre(c);
    os << " at (" << p.x() << ", " << p.y() << ") is " << to_string(map.colour(c));
  } else {
    os << " is outside the map";
  }
  return os.str();
}

void require_white(const GridMap& map, CellIndex c, PlanFailure failure, const char* role) {
  if (!map.is_white(c)) throw PlanError(failure, describe_cell(map, role, c));
}

// Open-list entry, ordered by (f, h, insertion counter): among equal f the search prefers the
// node nearer the goal, and among full ties the earlier one, so a map always gives one path.
struct Entry {
  double f, h;
  std::uint64_t order;
  int node;
  bool operator>(const Entry& o) const {
    return std::tie(f, h, order) > std::tie(o.f, o.h, o.order);
  }
};

std::vector<CellIndex> unwind(const std::vector<int>& parent, int goal, int nx) {
  std::vector<CellIndex> path;
  for (int n = goal; n >= 0; n = parent[static_cast<std::size_t>(n)]) path.push_back({n % nx, n / nx});
  std::reverse(path.begin(), path.end());
  return path;
}

// Exact division rounding towards minus infinity / plus infinity (den > 0).
long long floor_div(long long num, long long den) {
  const long long q = num / den;
  return (num % den != 0 && num < 0) ? q - 1 : q;
}
long long ceil_div(long long num, long long den) { return -floor_div(-num, den); }

bool column_white(const GridMap& map, int i, long long jlo, long long jhi) {
  for (long long j = jlo; j <= jhi; ++j)
    if (!map.is_white({i, static_cast<int>(j)})) return false;
  return true;
}

}  // namespace

const char* to_string(PlanFailure f) {
  switch (f) {
    case PlanFailure::StartNotWhite: return "start not white";
    case PlanFailure::GoalNotWhite: return "goal not white";
    case PlanFailure::NoPath: return "no path";
  }
  return "unknown";
}

std::vector<CellIndex> astar(const GridMap& map, CellIndex start, CellIndex goal) {
  require_white(map, start, PlanFailure::StartNotWhite, "start");
  require_white(map, goal, PlanFailure::GoalNotWhite, "goal");

  const int nx = map.nx();
  const std::size_t n_cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(map.ny());
  const auto id = [nx](CellIndex c) { return c.j * nx + c.i; };
  std::vector<double> g(n_cells, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n_cells, -1);
  std::vector<bool> closed(n_cells, false);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::uint64_t counter = 0;

  g[static_cast<std::size_t>(id(start))] = 0.0;
  const double h0 = heuristic(start, goal);
  open.push({h0, h0, counter++, id(start)});
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    const auto ue = static_cast<std::size_t>(e.node);
    if (closed[ue]) continue;
    closed[ue] = true;
    const CellIndex u{e.node % nx, e.node / nx};
    if (u == goal) return unwind(parent, e.node, nx);
    for (const Move& m : kMoves) {
      if (!move_allowed(map, u, m)) continue;
      const CellIndex v{u.i + m.di, u.j + m.dj};
      const auto vi = static_cast<std::size_t>(id(v));
      const double gv = g[ue] + ((m.di != 0 && m.dj != 0) ? kCellSize * kSqrt2 : kCellSize);
      if (closed[vi] || !(gv < g[vi])) continue;
      g[vi] = gv;
      parent[vi] = e.node;
      const double hv = heuristic(v, goal);
      open.push({gv + hv, hv, counter++, id(v)});
    }
  }
  throw PlanError(PlanFailure::NoPath, "the white cells reachable from start cell (" + std::to_string(start.i) +
                                           ", " + std::to_string(start.j) + ") do not include goal cell (" +
                                           std::to_string(goal.i) + ", " + std::to_string(goal.j) + ")");
}

double path_length(const std::vector<CellIndex>& path) {
  // Counting the two kinds of move first keeps the sum free of accumulated rounding.
  long long straight = 0, diagonal = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const bool diag = path[k].i != path[k - 1].i && path[k].j != path[k - 1].j;
    ++(diag ? diagonal : straight);
  }
  return kCellSize * (static_cast<double>(straight) + kSqrt2 * static_cast<double>(diagonal));
}

bool segment_clear(const GridMap& map, CellIndex a, CellIndex b) {
  if (a.i > b.i) std::swap(a, b);
  // Doubled cell coordinates: centres are odd, cell edges even, so everything stays integer.
  const long long ax = 2LL * a.i + 1, ay = 2LL * a.j + 1, bx = 2LL * b.i + 1, by = 2LL * b.j + 1;
  const long long dx = bx - ax, dy = by - ay;
  if (dx == 0) return column_white(map, a.i, std::min(a.j, b.j), std::max(a.j, b.j));
  for (int i = a.i; i <= b.i; ++i) {
    // The part of the segment over column i spans x in [xl, xr]; y = (ay*dx + (x-ax)*dy) / dx.
    const long long xl = std::max(2LL * i, ax), xr = std::min(2LL * i + 2, bx);
    const long long nl = ay * dx + (xl - ax) * dy, nr = ay * dx + (xr - ax) * dy;
    const long long ylo = std::min(nl, nr), yhi = std::max(nl, nr);
    // Closed cells [2j, 2j+2] that the closed y-range touches: a corner hit counts all its cells.
    const long long jlo = ceil_div(ylo, 2 * dx) - 1, jhi = floor_div(yhi, 2 * dx);
    if (!column_white(map, i, jlo, jhi)) return false;
  }
  return true;
}

std::vector<CellIndex> make_waypoints(const GridMap& map, const std::vector<CellIndex>& path) {
  if (path.empty()) return {};
  const std::size_t n = path.size();
  std::vector<CellIndex> rev{path[n - 1]};
  // k runs over the 1-based indices n-1 .. 1 of MODEL.md section 6; S[k] is path[k - 1].
  for (std::size_t k = n - 1; k >= 1; --k) {
    if (!segment_clear(map, rev.back(), path[k - 1]) && rev.back() != path[k]) rev.push_back(path[k]);
  }
  if (rev.back() != path.front()) rev.push_back(path.front());
  std::reverse(rev.begin(), rev.end());
  return rev;
}

namespace {

CellIndex endpoint_cell(const GridMap& map, const Vec2& p, PlanFailure failure, const char* role) {
  const std::optional<CellIndex> c = map.cell_of(p);
  if (!c) {
    std::ostringstream os;
    os << role << " (" << p.x() << ", " << p.y() << ") is outside the arena";
    throw PlanError(failure, os.str());
  }
  require_white(map, *c, failure, role);
  return *c;
}

}  // namespace

Plan make_plan(const GridMap& map, const Vec2& start, const Vec2& goal) {
  const CellIndex s = endpoint_cell(map, start, PlanFailure::StartNotWhite, "start");
  const CellIndex t = endpoint_cell(map, goal, PlanFailure::GoalNotWhite, "goal");
  Plan plan;
  plan.path = astar(map, s, t);
  plan.path_length_m = path_length(plan.path);
  plan.waypoints = make_waypoints(map, plan.path);
  return plan;
}

}  // namespace herd
