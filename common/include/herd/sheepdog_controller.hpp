// The sheepdog's guidance: alternates the positioning and pushing laws along the waypoints.
#pragma once

#include "herd/grid_map.hpp"
#include "herd/sheepdog_strategy.hpp"

namespace herd {

/// The paper's strategy, `paper` in the strategy registry.
class SheepdogController : public SheepdogStrategy {
 public:
  /// `map` is used to notice a pbar that lies outside the arena or inside an obstacle.
  SheepdogController(SheepdogConfig config, const GridMap& map);

  /// One control step at simulated time t (seconds).
  SheepdogStep step(const Vec2& p_s, const Vec2& c_F, double t) override;

  /// Resume from a known phase and waypoint (after a restart).
  void restore(Phase phase, std::size_t waypoint) override;

  Phase phase() const override { return phase_; }
  std::size_t waypoint() const override { return waypoint_; }
  const SheepdogConfig& config() const override { return config_; }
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
