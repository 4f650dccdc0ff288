// The `routed` sheepdog: pushes that descend the formation's distance field, a radial approach from
// outside the sensing disc on the dog's own A*, continuous pushing (docs/strategies.md derives it).
#include "herd/routed_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace herd {

namespace {
constexpr double kPi = 3.14159265358979323846;
// The dog counts as outside the sensing disc beyond 2 R_F + this: the reach flood fill and the
// route to a radial staging point keep the same distance, so the route stays where the reach was.
constexpr double kOutsideMargin = 0.05;

std::string describe(const char* what, std::size_t index, const Vec2& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s %zu at (%.2f, %.2f)", what, index, p.x(), p.y());
  return buf;
}

// Parameter along segment a-b of the closest point to q, in [0, 1].
double along(const Vec2& a, const Vec2& b, const Vec2& q) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 1.0;
}
}  // namespace

RoutedStrategy::RoutedStrategy(SheepdogConfig config, const GridMap& map, RoutedParams params)
    : config_(std::move(config)), map_(map), p_(params), field_(map, config_.goal, config_.R_F) {
  if (config_.waypoints.size() < 2)
    throw std::invalid_argument("the sheepdog needs at least two waypoints (start and goal)");
  path_ = config_.waypoints;
  path_.back() = config_.goal;
  best_potential_ = std::numeric_limits<double>::infinity();
}

void RoutedStrategy::restore(Phase phase, std::size_t waypoint) {
  phase_ = phase;
  segment_ = std::min(std::max<std::size_t>(waypoint, 1), path_.size() - 1) - 1;
  route_.clear();
  planned_at_ = -1.0;
  reached_at_ = -1.0;
  pushing_ = false;
  staging_ = false;
  blocked_since_ = -1.0;
  best_potential_ = std::numeric_limits<double>::infinity();
}

void RoutedStrategy::observe_sheep(const std::vector<Vec2>& positions) {
  sheep_ = positions;
  distortion_ = 0.0;
  for (const ShapeEdge& e : config_.edges)
    if (e.from < positions.size() && e.to < positions.size() && e.d > 0.0)
      distortion_ = std::max(distortion_, std::abs((positions[e.from] - positions[e.to]).norm() - e.d) / e.d);
}

// The formation flees at its full speed whenever the dog is inside 2 R_F, so the dog's speed sets
// the gap: at the formation's speed the gap holds and the push is continuous. Slower near the
// formation (never onto it), and slower as the distortion grows, so that the followers catch up.
double RoutedStrategy::push_speed(double r, double t) const {
  const double r_min = config_.R_F + p_.gap, r_push = p_.push_factor * config_.R_F;
  // A push starts gently: the formation moves only while the dog is inside 2 R_F, so a slow dog
  // moves it in short steps at the dog's mean speed, and the followers start with the leader.
  const double ramp = pushing_ ? std::clamp(0.3 + 0.7 * (t - push_began_) / p_.ramp_s, 0.3, 1.0) : 1.0;
  if (r >= 2.0 * config_.R_F) return ramp * config_.speed;  // the formation stands still: close in
  const double span = std::max(1e-9, p_.distortion_hard - p_.distortion_soft);
  // Past distortion_hard the dog backs off, out of the disc, so that the formation stops at once.
  const double shape = std::clamp((p_.distortion_hard - distortion_) / span, -0.5, 1.0);
  const double near = std::clamp((r - r_min) / std::max(1e-9, r_push - r_min), 0.0, 1.0);
  return p_.push_speed * config_.speed * (shape > 0.0 ? ramp * shape * near : shape);
}

void RoutedStrategy::advance(const Vec2& c_F, SheepdogStep& out) {
  // The waypoint reported is the path's next vertex that c_F has not reached or passed.
  while (segment_ + 2 < path_.size()) {
    const Vec2& a = path_[segment_];
    const Vec2& b = path_[segment_ + 1];
    if ((c_F - b).norm() >= config_.params.tol_waypoint && along(a, b, c_F) < 1.0) break;
    out.events.push_back(describe("waypoint reached", segment_ + 1, b));
    ++segment_;
  }
}

std::optional<Phase> RoutedStrategy::ended(const Vec2& c_F, bool have_push, double t, SheepdogStep& out) {
  char buf[220];
  if (have_push) {
    blocked_since_ = -1.0;
  } else {
    if (blocked_since_ < 0.0) blocked_since_ = t;
    if (t - blocked_since_ >= config_.stall_after_s) {
      std::snprintf(buf, sizeof buf, "blocked: no push the sheepdog can make moves c_F (%.2f, %.2f) nearer the "
                    "goal, for %.1f s", c_F.x(), c_F.y(), t - blocked_since_);
      out.events.push_back(buf);
      return Phase::Blocked;
    }
  }
  const double u = field_.potential(c_F);
  if (u < best_potential_ - 0.05) {
    best_potential_ = u;
    best_at_ = t;
  } else if (t - best_at_ >= p_.no_progress_s) {
    std::snprintf(buf, sizeof buf, "stalled: c_F (%.2f, %.2f) came no nearer the goal for %.1f s", c_F.x(),
                  c_F.y(), t - best_at_);
    out.events.push_back(buf);
    return Phase::Stalled;
  }
  return std::nullopt;
}

void RoutedStrategy::refresh_reach(const Vec2& p_s, const Vec2& c_F, double t) {
  if (reached_at_ >= 0.0 && t - reached_at_ < p_.replan_s && (c_F - reached_for_).norm() < 0.1) return;
  const double clearance = std::min(p_.clearance, std::max(0.0, free_distance(map_, p_s) - 0.01));
  const auto& cells = field_.cell_free();
  outside_ = DogReach(map_, cells, p_s, c_F, 2.0 * config_.R_F + kOutsideMargin, clearance);
  around_ = DogReach(map_, cells, p_s, c_F, std::min(config_.R_F + p_.gap, (p_s - c_F).norm() - 0.05), clearance);
  reached_at_ = t;
  reached_for_ = c_F;
}

// `solid`: how far from c_F the route keeps (0: R_F + gap).
Vec2 RoutedStrategy::position(const Vec2& p_s, const Vec2& c_F, const Vec2& target, double solid, double t) {
  if (route_.empty() || t - planned_at_ >= p_.replan_s || (target - planned_for_).norm() > 0.2) {
    route_ = dog_route(map_, p_s, target, c_F, config_.R_F, p_, solid);
    planned_at_ = t;
    planned_for_ = target;
  }
  if (route_.empty()) return Vec2::Zero();
  // Drop what is behind, then head for the furthest point of the next 0.8 m in straight line of sight.
  std::size_t near = 0;
  for (std::size_t k = 1; k < route_.size(); ++k)
    if ((route_[k] - p_s).norm() < (route_[near] - p_s).norm()) near = k;
  route_.erase(route_.begin(), route_.begin() + static_cast<std::ptrdiff_t>(near));
  const double keep_out = route_keep_out((p_s - c_F).norm(), solid, config_.R_F, p_);
  Vec2 aim = route_.front();
  for (std::size_t k = 1; k < route_.size() && k <= 8; ++k)
    if (segment_free(map_, p_s, route_[k], std::min(p_.clearance, free_distance(map_, p_s)), c_F, keep_out))
      aim = route_[k];
  // Inside the sensing disc every move pushes the formation: no faster than a push.
  const double r = (p_s - c_F).norm();
  return (r < 2.0 * config_.R_F + 0.1 ? std::max(push_speed(r, t), 0.3 * config_.speed) : config_.speed) *
         unit(aim - p_s);
}

// On the line behind c_F (within engage of it, release once pushing) the dog pushes: along the push
// direction, steered back onto the line. Elsewhere it goes to where the push starts: the staging
// point outside the sensing disc for a radial push, the pushing point itself otherwise.
Vec2 RoutedStrategy::drive(const Vec2& p_s, const Vec2& c_F, const PushChoice& push, double t, SheepdogStep& out) {
  Vec2 d = push.direction;
  // A push in force turns towards the new direction at turn_rate_deg/s: the dog turns the push by
  // moving sideways, and a sudden jump would take it out of the sensing disc (stop and go).
  const double cosine = std::clamp(push_dir_.dot(d), -1.0, 1.0);
  if (pushing_ && cosine > std::cos(45.0 * kPi / 180.0)) {
    const double step = p_.turn_rate_deg * kPi / 180.0 * std::max(0.0, t - pushed_at_);
    const double angle = std::acos(cosine);
    if (angle > step) d = rotate(push_dir_, (push_dir_.x() * d.y() - push_dir_.y() * d.x() > 0 ? step : -step));
  }
  pushed_at_ = t;
  const Vec2 rel = p_s - c_F;
  const double r = rel.norm(), behind = -rel.dot(d);
  const Vec2 off = rel + behind * d;  // from the line c_F - s d to the dog
  const double reach = 2.0 * config_.R_F + p_.stage_margin + (pushing_ ? 0.4 : 0.1);
  const bool on_line = behind > 0.0 && r < reach && off.norm() < (pushing_ ? p_.release : p_.engage) &&
                       (push.radial || (push.point - p_s).norm() < (pushing_ ? p_.release : p_.engage));
  if (on_line != pushing_)
    out.events.push_back(describe(on_line ? "phase pushing towards waypoint" : "phase positioning towards waypoint",
                                  segment_ + 1, path_[segment_ + 1]));
  if (on_line && !pushing_) push_began_ = t;
  pushing_ = on_line;
  phase_ = on_line ? Phase::Pushing : Phase::Positioning;
  // A radial staging point was found reachable outside the sensing disc: the route keeps outside
  // it too, or the dog cuts into the disc, counts as inside, and loses the radial push it went for.
  staging_ = !on_line && push.radial;
  if (!on_line)
    return push.radial ? position(p_s, c_F, push.staging, 2.0 * config_.R_F + kOutsideMargin, t)
                       : position(p_s, c_F, push.point, 0.0, t);
  push_dir_ = d;
  route_.clear();
  return push_speed(r, t) * unit(d - p_.push_gain * off);
}

SheepdogStep RoutedStrategy::step(const Vec2& p_s, const Vec2& c_F, double t) {
  SheepdogStep out;
  const bool over = phase_ == Phase::Done || phase_ == Phase::Stalled || phase_ == Phase::Blocked;
  if (!over) {
    advance(c_F, out);
    if ((c_F - config_.goal).norm() < config_.params.tol_waypoint) {
      segment_ = path_.size() - 2;
      phase_ = Phase::Done;
      out.events.push_back(describe("goal reached: c_F within tol_waypoint of waypoint", segment_ + 1, config_.goal));
    }
  }
  if (over || phase_ == Phase::Done) {
    out.phase = phase_;
    out.waypoint = waypoint();
    return out;
  }
  refresh_reach(p_s, c_F, t);
  // On its way to a radial staging point the dog still counts as outside up to 2 R_F itself (the
  // formation does not move yet): a dip of a centimetre into the margin must not drop the push it
  // is going for for one that needs no staging, and back (the dog would hover on the disc's rim).
  const double rim = 2.0 * config_.R_F + (staging_ ? 0.0 : kOutsideMargin);
  const bool inside = (p_s - c_F).norm() < rim;
  const PushInputs in{map_, field_, c_F, p_s, config_.R_F, inside ? nullptr : &outside_, &around_,
                      pushing_ ? &push_dir_ : nullptr, &sheep_};
  const auto push = choose_push_point(in, p_);
  if (const auto end = ended(c_F, push.has_value(), t, out)) {
    phase_ = *end;
  } else {
    out.v = push ? drive(p_s, c_F, *push, t, out) : Vec2::Zero().eval();
    // Nowhere to push from, or no way there: out of the sensing disc, so as not to push the wrong
    // way, and far enough out that the radial approaches count again.
    if (!push || (!pushing_ && out.v.norm() < 1e-12)) {
      pushing_ = false;
      phase_ = Phase::Positioning;
      if ((p_s - c_F).norm() < 2.0 * config_.R_F + 0.1) out.v = config_.speed * unit(p_s - c_F);
    }
  }
  if (phase_ == Phase::Stalled || phase_ == Phase::Blocked) out.v = Vec2::Zero();
  out.v = safe_velocity(map_, p_s, out.v, p_.clearance * 0.5);
  out.phase = phase_;
  out.waypoint = waypoint();
  return out;
}

}  // namespace herd
