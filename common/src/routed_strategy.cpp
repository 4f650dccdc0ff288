// The `routed` sheepdog: its own A* to a reachable pushing point, then continuous pushing along the path.
#include "herd/routed_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace herd {

namespace {
std::string describe(const char* what, std::size_t index, const Vec2& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s %zu at (%.2f, %.2f)", what, index, p.x(), p.y());
  return buf;
}

// Closest point to q on segment a-b, and its parameter along it in [0, 1].
std::pair<Vec2, double> project(const Vec2& a, const Vec2& b, const Vec2& q) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 1.0;
  return {a + s * ab, s};
}
}  // namespace

RoutedStrategy::RoutedStrategy(SheepdogConfig config, const GridMap& map, RoutedParams params)
    : config_(std::move(config)), map_(map), p_(params) {
  if (config_.waypoints.size() < 2)
    throw std::invalid_argument("the sheepdog needs at least two waypoints (start and goal)");
  path_ = config_.waypoints;
  path_.back() = config_.goal;
  best_remaining_ = std::numeric_limits<double>::infinity();
}

void RoutedStrategy::restore(Phase phase, std::size_t waypoint) {
  phase_ = phase;
  segment_ = std::min(std::max<std::size_t>(waypoint, 1), path_.size() - 1) - 1;
  route_.clear();
  planned_at_ = -1.0;
  blocked_since_ = -1.0;
  best_remaining_ = std::numeric_limits<double>::infinity();
}

void RoutedStrategy::observe_sheep(const std::vector<Vec2>& positions) {
  distortion_ = 0.0;
  for (const ShapeEdge& e : config_.edges)
    if (e.from < positions.size() && e.to < positions.size() && e.d > 0.0)
      distortion_ = std::max(distortion_, std::abs((positions[e.from] - positions[e.to]).norm() - e.d) / e.d);
}

// The formation moves only while the dog is inside 2 R_F: a dog that slows down lets it stop and its
// followers catch up, which is how the distortion is held within bounds.
double RoutedStrategy::push_speed() const {
  const double span = std::max(1e-9, p_.distortion_hard - p_.distortion_soft);
  return p_.push_speed * std::clamp((p_.distortion_hard - distortion_) / span, 0.0, 1.0) * config_.speed;
}

double RoutedStrategy::remaining(const Vec2& c_F) const {
  const Vec2& a = path_[segment_];
  const Vec2& b = path_[segment_ + 1];
  double d = (b - project(a, b, c_F).first).norm() + (project(a, b, c_F).first - c_F).norm();
  for (std::size_t k = segment_ + 1; k + 1 < path_.size(); ++k) d += (path_[k + 1] - path_[k]).norm();
  return d;
}

Vec2 RoutedStrategy::wanted_direction(const Vec2& c_F) const {
  const Vec2& a = path_[segment_];
  const Vec2& b = path_[segment_ + 1];
  const auto [q, s] = project(a, b, c_F);
  if (s >= 1.0 || (b - a).norm() < 1e-9) return unit(b - c_F);
  return unit(unit(b - a) + p_.cross_track_gain * (q - c_F));
}

void RoutedStrategy::advance(const Vec2& c_F, SheepdogStep& out) {
  // The next segment starts once c_F is at the waypoint or past it: turning earlier would cut the
  // corner into the obstacle the path bends around.
  while (segment_ + 2 < path_.size()) {
    const Vec2& a = path_[segment_];
    const Vec2& b = path_[segment_ + 1];
    if ((c_F - b).norm() >= config_.params.tol_waypoint && project(a, b, c_F).second < 1.0) break;
    out.events.push_back(describe("waypoint reached", segment_ + 1, b));
    ++segment_;
  }
}

bool RoutedStrategy::stalled(const Vec2& c_F, bool have_point, double t, SheepdogStep& out) {
  char buf[200];
  if (have_point) {
    blocked_since_ = -1.0;
  } else {
    if (blocked_since_ < 0.0) blocked_since_ = t;
    if (t - blocked_since_ >= config_.stall_after_s) {
      std::snprintf(buf, sizeof buf, "stalled: no pushing point the sheepdog can stand on moves c_F (%.2f, %.2f) "
                    "along the path, for %.1f s", c_F.x(), c_F.y(), t - blocked_since_);
      out.events.push_back(buf);
      return true;
    }
  }
  const double left = remaining(c_F);
  if (left < best_remaining_ - 0.05) {
    best_remaining_ = left;
    best_at_ = t;
  } else if (t - best_at_ >= p_.no_progress_s) {
    std::snprintf(buf, sizeof buf, "stalled: c_F (%.2f, %.2f) gained nothing along the path for %.1f s",
                  c_F.x(), c_F.y(), t - best_at_);
    out.events.push_back(buf);
    return true;
  }
  return false;
}

Vec2 RoutedStrategy::position(const Vec2& p_s, const Vec2& c_F, const Vec2& target, double t) {
  if (route_.empty() || t - planned_at_ >= p_.replan_s || (target - planned_for_).norm() > 0.2) {
    route_ = dog_route(map_, p_s, target, c_F, config_.R_F, p_);
    planned_at_ = t;
    planned_for_ = target;
  }
  if (route_.empty()) return Vec2::Zero();
  // Drop what is behind, then head for the furthest point of the next 0.8 m in straight line of sight.
  std::size_t near = 0;
  for (std::size_t k = 1; k < route_.size(); ++k)
    if ((route_[k] - p_s).norm() < (route_[near] - p_s).norm()) near = k;
  route_.erase(route_.begin(), route_.begin() + static_cast<std::ptrdiff_t>(near));
  const double keep_out = std::min(config_.R_F + p_.gap, (p_s - c_F).norm() - 0.05);
  Vec2 aim = route_.front();
  for (std::size_t k = 1; k < route_.size() && k <= 8; ++k)
    if (segment_free(map_, p_s, route_[k], std::min(p_.clearance, free_distance(map_, p_s)), c_F, keep_out))
      aim = route_[k];
  // Inside the sensing disc every move pushes the formation: no faster than a push.
  const bool inside = (p_s - c_F).norm() < 2.0 * config_.R_F + 0.1;
  return (inside ? push_speed() : config_.speed) * unit(aim - p_s);
}

SheepdogStep RoutedStrategy::step(const Vec2& p_s, const Vec2& c_F, double t) {
  SheepdogStep out;
  if (phase_ != Phase::Done && phase_ != Phase::Stalled) {
    advance(c_F, out);
    if ((c_F - config_.goal).norm() < config_.params.tol_waypoint && segment_ + 2 >= path_.size()) {
      phase_ = Phase::Done;
      out.events.push_back(describe("goal reached: c_F within tol_waypoint of waypoint", segment_ + 1, config_.goal));
    }
  }
  if (phase_ == Phase::Done || phase_ == Phase::Stalled) {
    out.phase = phase_;
    out.waypoint = waypoint();
    return out;
  }
  const auto choice = choose_push_point(map_, c_F, wanted_direction(c_F), config_.R_F, p_);
  if (stalled(c_F, choice.has_value(), t, out)) {
    phase_ = Phase::Stalled;
  } else if (!choice) {
    // Nowhere to push from yet: keep out of the sensing disc, so as not to push the wrong way.
    out.v = (p_s - c_F).norm() < 2.0 * config_.R_F ? config_.speed * unit(p_s - c_F) : Vec2::Zero().eval();
  } else {
    const double off = (choice->point - p_s).norm();
    // A push from the side turns the formation, which its followers cannot keep up with.
    const bool aligned = unit(c_F - p_s).dot(choice->direction) >= std::cos(p_.align_deg * 3.14159265358979 / 180.0);
    const Phase before = phase_;
    if (phase_ == Phase::Pushing && (off > p_.release || !aligned)) phase_ = Phase::Positioning;
    if (phase_ == Phase::Positioning && off < p_.engage && aligned &&
        segment_free(map_, p_s, choice->point, std::min(p_.clearance, free_distance(map_, p_s)), c_F, 0.0))
      phase_ = Phase::Pushing;
    if (phase_ != before)
      out.events.push_back(describe(phase_ == Phase::Pushing ? "phase pushing towards waypoint"
                                                             : "phase positioning towards waypoint",
                                    segment_ + 1, path_[segment_ + 1]));
    if (phase_ == Phase::Pushing) {
      route_.clear();
      out.v = push_speed() * unit(p_.push_gain * (choice->point - p_s) + choice->direction);
    } else {
      out.v = position(p_s, c_F, choice->point, t);
    }
  }
  if (phase_ == Phase::Stalled) out.v = Vec2::Zero();
  out.v = safe_velocity(map_, p_s, out.v, p_.clearance * 0.5);
  out.phase = phase_;
  out.waypoint = waypoint();
  return out;
}

}  // namespace herd
