// Geometry of the `routed` sheepdog: free space for the dog, pushing points, the dog's own A*.
#include "herd/routed_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace herd {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

double free_distance(const GridMap& map, const Vec2& p) {
  const Rect& a = map.arena();
  double d = std::min({p.x() - a.x, a.x + a.l - p.x(), p.y() - a.y, a.y + a.w - p.y()});
  if (d <= 0.0) return d;
  for (const Rect& r : map.obstacles()) {
    const double e = distance_to_rect(p, r);
    if (e <= 0.0) return 0.0;
    d = std::min(d, e);
  }
  return d;
}

namespace {
// Moving c_F a little along d must keep it on white cells (or, off them already, not bring it nearer
// to anything): the formation's disc then stays clear of obstacles.
bool formation_can_move(const GridMap& map, const Vec2& c_F, const Vec2& d) {
  const Vec2 ahead = c_F + 0.3 * d;
  const auto cell = map.cell_of(ahead);
  if (cell && map.is_white(*cell)) return true;
  return free_distance(map, ahead) > free_distance(map, c_F) + 0.05;
}
}  // namespace

std::optional<PushChoice> choose_push_point(const GridMap& map, const Vec2& c_F, const Vec2& u, double R_F,
                                            const RoutedParams& p) {
  const double r_max = p.push_factor * R_F, r_min = R_F + p.gap;
  const int turns = static_cast<int>(std::floor(p.max_turn_deg / 10.0 + 1e-9));
  for (int k = 0; k <= 2 * turns; ++k) {
    // 0, +10, -10, +20, -20, ... degrees: the smallest turn that works.
    const double deg = (k == 0) ? 0.0 : ((k % 2) ? 10.0 : -10.0) * ((k + 1) / 2);
    const Vec2 d = rotate(u, deg * kPi / 180.0);
    if (!formation_can_move(map, c_F, d)) continue;
    for (double r = r_max; r >= r_min - 1e-9; r -= 0.05) {
      const Vec2 point = c_F - r * d;
      if (free_distance(map, point) >= p.clearance) return PushChoice{point, d, deg};
    }
  }
  return std::nullopt;
}

bool segment_free(const GridMap& map, const Vec2& a, const Vec2& b, double clearance, const Vec2& c,
                  double keep_out) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.05)));
  for (int k = 0; k <= n; ++k) {
    const Vec2 q = a + (b - a) * (static_cast<double>(k) / n);
    if (free_distance(map, q) < clearance || (q - c).norm() < keep_out) return false;
  }
  return true;
}

Vec2 safe_velocity(const GridMap& map, const Vec2& p_s, const Vec2& v, double clearance) {
  if (v.norm() < 1e-12) return v;
  const double here = free_distance(map, p_s);
  for (int k = 0; k <= 18; ++k) {
    const double deg = (k == 0) ? 0.0 : ((k % 2) ? 10.0 : -10.0) * ((k + 1) / 2);
    const Vec2 w = rotate(v, deg * kPi / 180.0);
    const double ahead = free_distance(map, p_s + 0.05 * unit(w));
    // Fine when clear of obstacles, or when it does not bring the dog nearer to one.
    if (ahead >= clearance || ahead >= here) return w * (k == 0 ? 1.0 : std::cos(deg * kPi / 180.0));
  }
  return Vec2::Zero();
}

}  // namespace herd
