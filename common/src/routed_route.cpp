// The `routed` sheepdog's own A*: a weighted grid search around obstacles and the formation.
#include "herd/routed_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace herd {

namespace {

struct RouteGrid {
  const GridMap& map;
  Vec2 c_F;
  double clearance, keep_out, zone;
  double zone_cost;
  std::vector<std::int8_t> state;  // -1 unknown, 0 free, 1 blocked

  int index(CellIndex c) const { return c.j * map.nx() + c.i; }
  bool free(CellIndex c) {
    if (!map.in_range(c)) return false;
    std::int8_t& s = state[index(c)];
    if (s < 0) {
      const Vec2 q = map.centre(c);
      s = (free_distance(map, q) < clearance || (q - c_F).norm() < keep_out) ? 1 : 0;
    }
    return s == 0;
  }
  double factor(CellIndex c) const { return (map.centre(c) - c_F).norm() < zone ? zone_cost : 1.0; }
};

std::vector<Vec2> walk_back(const GridMap& map, const std::vector<int>& parent, int goal, const Vec2& to) {
  std::vector<Vec2> out{to};
  for (int k = parent[goal]; k >= 0 && parent[k] != k; k = parent[k])
    out.push_back(map.centre({k % map.nx(), k / map.nx()}));
  return {out.rbegin(), out.rend()};
}

}  // namespace

double route_keep_out(double r, double solid, double R_F, const RoutedParams& p) {
  if (solid > 0.0 && r >= solid) return solid;
  return std::min(solid > 0.0 ? solid : R_F + p.gap, std::max(0.0, r - 0.05));
}

std::vector<Vec2> dog_route(const GridMap& map, const Vec2& from, const Vec2& to, const Vec2& c_F, double R_F,
                            const RoutedParams& p, double solid) {
  const auto start = map.cell_of(from), goal = map.cell_of(to);
  if (!start || !goal) return {};
  // A dog already nearer than the limits (pressed to a wall, close to the formation) may leave.
  const double clearance = std::min(p.clearance, std::max(0.0, free_distance(map, from) - 0.01));
  const double keep_out = route_keep_out((from - c_F).norm(), solid, R_F, p);
  RouteGrid g{map, c_F, clearance, keep_out, 2.0 * R_F + p.zone_margin, p.zone_cost,
              std::vector<std::int8_t>(static_cast<std::size_t>(map.nx()) * map.ny(), -1)};
  // choose_push_point checked the point itself; its cell's centre may lie a few centimetres nearer
  // to an obstacle.
  if (free_distance(map, to) < clearance || (to - c_F).norm() < keep_out) return {};
  g.state[g.index(*goal)] = 0;
  const int n = map.nx() * map.ny();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::tuple<double, int>;  // f, index; ties by index keep the search deterministic
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int s = g.index(*start), e = g.index(*goal);
  cost[s] = 0.0;
  parent[s] = s;
  open.emplace((map.centre(*start) - to).norm(), s);
  static const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (k == e) return walk_back(map, parent, e, to);
    const CellIndex c{k % map.nx(), k / map.nx()};
    const double base = cost[k];
    if (f - (map.centre(c) - to).norm() > base + 1e-9) continue;  // stale entry
    for (int m = 0; m < 8; ++m) {
      const CellIndex nb{c.i + di[m], c.j + dj[m]};
      if (!g.free(nb)) continue;
      if (m >= 4 && (!g.free({c.i + di[m], c.j}) || !g.free({c.i, c.j + dj[m]}))) continue;
      const int q = g.index(nb);
      const double step = (m >= 4 ? std::sqrt(2.0) : 1.0) * kCellSize * g.factor(nb);
      if (base + step < cost[q] - 1e-12) {
        cost[q] = base + step;
        parent[q] = k;
        open.emplace(cost[q] + (map.centre(nb) - to).norm(), q);
      }
    }
  }
  return {};
}

}  // namespace herd
