// The `routed` sheepdog's maps: the formation's distance field to the goal and the dog's reach.
#include "herd/routed_field.hpp"

#include "herd/routed_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace herd {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
}  // namespace

FormationField::FormationField(const GridMap& map, const Vec2& goal, double R_F, double wall_band, double wall_cost)
    : map_(map), R_F_(R_F), goal_(goal), free_(static_cast<std::size_t>(map.nx()) * map.ny()), distance_(free_.size(), kInf) {
  const int n = map.nx() * map.ny();
  std::vector<double> factor(n, kInf);
  for (int k = 0; k < n; ++k) {
    const double fd = free_[k] = free_distance(map, map.centre({k % map.nx(), k / map.nx()}));
    if (fd >= R_F) factor[k] = 1.0 + wall_cost * std::max(0.0, R_F + wall_band - fd) / wall_band;
  }
  const auto g = map.cell_of(goal);
  outside_ = 1.0;
  if (!g) return;
  // Dijkstra from the goal; ties broken by index keep it deterministic.
  using Item = std::tuple<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start = g->j * map.nx() + g->i;
  distance_[start] = 0.0;
  open.emplace(0.0, start);
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > distance_[k]) continue;
    const int i = k % map.nx(), j = k / map.nx();
    for (int m = 0; m < 8; ++m) {
      const CellIndex nb{i + kDi[m], j + kDj[m]};
      if (!map.in_range(nb)) continue;
      const int q = nb.j * map.nx() + nb.i;
      if (!std::isfinite(factor[q])) continue;
      if (m >= 4 && (!std::isfinite(factor[j * map.nx() + nb.i]) || !std::isfinite(factor[nb.j * map.nx() + i])))
        continue;
      const double step = (m >= 4 ? std::sqrt(2.0) : 1.0) * kCellSize * 0.5 * (factor[k] + factor[q]);
      if (d + step < distance_[q]) {
        distance_[q] = d + step;
        open.emplace(distance_[q], q);
      }
    }
  }
  for (double d : distance_)
    if (std::isfinite(d)) outside_ = std::max(outside_, d + 1.0);
}

bool FormationField::fits(const Vec2& c_F) const {
  const auto c = map_.cell_of(c_F);
  return c && std::isfinite(distance_[c->j * map_.nx() + c->i]) && free_distance(map_, c_F) >= R_F_;
}

double FormationField::potential(const Vec2& c_F) const {
  const auto c = map_.cell_of(c_F);
  if (!c) return kInf;
  const double fd = free_distance(map_, c_F);
  if (fd <= 0.0) return kInf;
  const double d = distance_[c->j * map_.nx() + c->i];
  if (fd >= R_F_ && std::isfinite(d)) return d + (c_F - map_.centre(*c)).norm();
  // Overlapping a wall by R_F - fd: out of it first, whatever the distance to the goal.
  return outside_ + 100.0 * std::max(0.0, R_F_ - fd) + (std::isfinite(d) ? 0.0 : 10.0);
}

DogReach::DogReach(const GridMap& map, const std::vector<double>& cell_free, const Vec2& from, const Vec2& c_F,
                   double keep_out, double clearance)
    : cells_(static_cast<std::size_t>(map.nx()) * map.ny(), 0) {
  const auto s = map.cell_of(from);
  if (!s) return;
  const double keep2 = keep_out * keep_out;
  auto free = [&](const CellIndex& c) {
    return map.in_range(c) && cell_free[c.j * map.nx() + c.i] >= clearance &&
           (map.centre(c) - c_F).squaredNorm() >= keep2;
  };
  std::queue<CellIndex> open;
  cells_[s->j * map.nx() + s->i] = 1;
  open.push(*s);
  while (!open.empty()) {
    const CellIndex c = open.front();
    open.pop();
    for (int m = 0; m < 4; ++m) {
      const CellIndex nb{c.i + kDi[m], c.j + kDj[m]};
      if (!free(nb) || cells_[nb.j * map.nx() + nb.i]) continue;
      cells_[nb.j * map.nx() + nb.i] = 1;
      open.push(nb);
    }
  }
}

bool DogReach::reaches(const GridMap& map, const Vec2& p) const {
  const auto c = map.cell_of(p);
  return c && !cells_.empty() && cells_[c->j * map.nx() + c->i];
}

}  // namespace herd
