// The sheepdog's guidance: alternates the positioning and pushing laws along the waypoints.
#include "herd/sheepdog_controller.hpp"

#include <cstdio>
#include <stdexcept>

namespace herd {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Positioning: return "positioning";
    case Phase::Pushing: return "pushing";
    case Phase::Done: return "done";
    case Phase::Stalled: return "stalled";
    case Phase::Blocked: return "blocked";
  }
  return "?";
}

namespace {
std::string describe(const char* what, std::size_t index, const Vec2& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s %zu at (%.2f, %.2f)", what, index, p.x(), p.y());
  return buf;
}
}  // namespace

SheepdogController::SheepdogController(SheepdogConfig config, const GridMap& map)
    : config_(std::move(config)), map_(map) {
  if (config_.waypoints.size() < 2)
    throw std::invalid_argument("the sheepdog needs at least two waypoints (start and goal)");
}

void SheepdogController::restore(Phase phase, std::size_t waypoint) {
  phase_ = phase;
  waypoint_ = std::min(std::max<std::size_t>(waypoint, 1), config_.waypoints.size() - 1);
  blocked_since_ = -1.0;
}

Vec2 SheepdogController::p_d() const {
  return at_last_waypoint() ? config_.goal : config_.waypoints[waypoint_];
}

SheepdogStep SheepdogController::step(const Vec2& p_s, const Vec2& c_F, double t) {
  SheepdogStep out;
  const double R = config_.R_F;
  const ControlParams& c = config_.params;

  if (phase_ == Phase::Pushing && (c_F - p_d()).norm() < c.tol_waypoint) {
    if (at_last_waypoint()) {
      phase_ = Phase::Done;
      out.events.push_back(describe("goal reached: c_F within tol_waypoint of waypoint", waypoint_, p_d()));
    } else {
      out.events.push_back(describe("waypoint reached", waypoint_, p_d()));
      ++waypoint_;
      phase_ = Phase::Positioning;
      out.events.push_back(describe("phase positioning towards waypoint", waypoint_, p_d()));
    }
  }

  if (phase_ == Phase::Positioning) {
    const Vec2 target = pbar(c_F, p_d(), R);
    // MODEL.md section 10: a pbar the sheepdog cannot stand on is reported, not papered over.
    if (map_.is_blocked(target)) {
      if (blocked_since_ < 0.0) blocked_since_ = t;
      if (t - blocked_since_ >= config_.stall_after_s) {
        phase_ = Phase::Stalled;
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "stalled: pbar (%.2f, %.2f) outside the arena or inside an obstacle for %.1f s",
                      target.x(), target.y(), t - blocked_since_);
        out.events.push_back(buf);
      }
    } else {
      blocked_since_ = -1.0;
    }
    if (phase_ == Phase::Positioning && (p_s - target).norm() < c.tol_position) {
      phase_ = Phase::Pushing;
      out.events.push_back(describe("phase pushing towards waypoint", waypoint_, p_d()));
    }
  }

  switch (phase_) {
    case Phase::Positioning:
      out.v = positioning_velocity(p_s, c_F, p_d(), R, config_.speed);
      break;
    case Phase::Pushing:
      out.v = pushing_velocity(p_s, c_F, p_d(), R, c.eta_bar, config_.speed);
      break;
    case Phase::Done:
    case Phase::Stalled:
    case Phase::Blocked:
      out.v = Vec2::Zero();
      break;
  }
  out.phase = phase_;
  out.waypoint = waypoint_;
  return out;
}

}  // namespace herd
