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
// How much the potential falls when c_F moves a step along d; <= 0 when it does not, or when the
// formation would pass where the potential is infinite on the way.
double gain_along(const PushInputs& in, const Vec2& d, double step, double sheep_margin) {
  // Near the goal a full step would overshoot it: every direction would seem to lose.
  step = std::min(step, std::max(0.05, (in.field.goal() - in.c_F).norm()));
  // The disc about c_F is the formation's shape only roughly (it turns, it stretches): its sheep
  // themselves must stay clear, or get no nearer to what they are close to already.
  if (in.sheep)
    for (const Vec2& q : *in.sheep) {
      const double now = free_distance(in.map, q), then = free_distance(in.map, q + step * d);
      if (then < sheep_margin && then < now) return 0.0;
    }
  const double here = in.field.potential(in.c_F);
  const double mid = in.field.potential(in.c_F + 0.5 * step * d);
  const double ahead = in.field.potential(in.c_F + step * d);
  if (!std::isfinite(mid) || !std::isfinite(ahead)) return 0.0;
  return std::isfinite(here) ? here - ahead : 1.0;
}

// The nearest point to c_F - r_max d (r_max down to r_min in 5 cm steps) that the dog can stand on.
std::optional<Vec2> standing_point(const PushInputs& in, const Vec2& d, double r_max, double r_min, double clearance) {
  for (double r = r_max; r >= r_min - 1e-9; r -= 0.05) {
    const Vec2 q = in.c_F - r * d;
    if (free_distance(in.map, q) >= clearance) return q;
  }
  return std::nullopt;
}

// A candidate push along d: radial, steered (the push in force, slightly turned) or, with
// `any_point`, from any point the dog can reach around the formation. Score: the gain, halved for
// a non-radial approach, with a bonus for keeping the push in force (no flip-flop between sides).
std::optional<PushChoice> candidate(const PushInputs& in, const RoutedParams& p, const Vec2& d, double gain,
                                    bool any_point) {
  const double r_push = p.push_factor * in.R_F, r_min = in.R_F + p.gap;
  const auto point = standing_point(in, d, r_push, r_min, p.clearance);
  if (!point) return std::nullopt;
  PushChoice c{*point, d, in.c_F - (2.0 * in.R_F + p.stage_margin) * d, false, gain};
  const bool steered = in.current && d.dot(*in.current) >= std::cos(p.steer_deg * kPi / 180.0);
  c.radial = steered || (in.outside && in.outside->reaches(in.map, c.staging) &&
                         segment_free(in.map, c.staging, c.point, p.clearance, in.c_F, 0.0));
  if (!c.radial && !(any_point && in.around && in.around->reaches(in.map, c.point))) return std::nullopt;
  if (!c.radial) c.gain *= 0.5;
  if (in.current && d.dot(*in.current) >= std::cos(15.0 * kPi / 180.0)) c.gain += 0.15 * p.push_step;
  return c;
}
}  // namespace

std::optional<PushChoice> choose_push_point(const PushInputs& in, const RoutedParams& p) {
  std::optional<PushChoice> best;
  for (int pass = 0; pass < 2 && !best; ++pass) {
    for (int k = 0; k < 36; ++k) {
      const Vec2 d = rotate({1.0, 0.0}, k * 10.0 * kPi / 180.0);
      const double gain = gain_along(in, d, p.push_step, p.sheep_margin);
      if (gain <= 1e-6) continue;
      const auto c = candidate(in, p, d, gain, /*any_point=*/pass == 1);
      if (c && (!best || c->gain > best->gain + 1e-12)) best = c;
    }
    // The push in force, exactly, beside the 10-degree grid: it must not be lost between two cells.
    if (in.current) {
      const double gain = gain_along(in, *in.current, p.push_step, p.sheep_margin);
      const auto c = gain > 1e-6 ? candidate(in, p, *in.current, gain, pass == 1) : std::nullopt;
      if (c && (!best || c->gain > best->gain + 1e-12)) best = c;
    }
  }
  return best;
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
