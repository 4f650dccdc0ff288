// The sheepdog's guidance: alternates the positioning and pushing laws along the waypoints.
#pragma once

#include "herd/grid_map.hpp"
#include "herd/laws.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace herd {

enum class Phase { Positioning, Pushing, Done, Stalled };

const char* to_string(Phase p);

struct SheepdogConfig {
  std::vector<Vec2> waypoints;  ///< centres, start first; at least two
  Vec2 goal{0.0, 0.0};          ///< c_FF, metres; the last waypoint is pushed towards it
  double R_F = 0.0;             ///< metres
  double speed = 1.0;           ///< k, m/s
  ControlParams params;
  double stall_after_s = 5.0;   ///< pbar unreachable this long (simulated seconds) -> Stalled
};

struct SheepdogStep {
  Vec2 v{0.0, 0.0};             ///< commanded velocity, m/s
  Phase phase = Phase::Positioning;
  std::size_t waypoint = 1;     ///< index of p_d in waypoints
  std::vector<std::string> events;  ///< what changed in this step, for events.log
};

class SheepdogController {
 public:
  /// `map` is used to notice a pbar that lies outside the arena or inside an obstacle.
  SheepdogController(SheepdogConfig config, const GridMap& map);

  /// One control step at simulated time t (seconds).
  SheepdogStep step(const Vec2& p_s, const Vec2& c_F, double t);

  /// Resume from a known phase and waypoint (after a restart).
  void restore(Phase phase, std::size_t waypoint);

  Phase phase() const { return phase_; }
  std::size_t waypoint() const { return waypoint_; }
  const SheepdogConfig& config() const { return config_; }
  /// The point currently pushed towards: the waypoint, or c_FF at the last one.
  Vec2 p_d() const;

 private:
  bool at_last_waypoint() const { return waypoint_ + 1 >= config_.waypoints.size(); }

  SheepdogConfig config_;
  const GridMap& map_;
  Phase phase_ = Phase::Positioning;
  std::size_t waypoint_ = 1;
  double blocked_since_ = -1.0;  // simulated time pbar became unreachable, or < 0
};

}  // namespace herd
