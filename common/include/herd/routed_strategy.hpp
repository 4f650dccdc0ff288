// The `routed` sheepdog: its own A* to a reachable pushing point, then continuous pushing along the path.
#pragma once

#include "herd/grid_map.hpp"
#include "herd/routed_geometry.hpp"
#include "herd/sheepdog_strategy.hpp"

namespace herd {

constexpr const char* kRoutedStrategy = "routed";

class RoutedStrategy : public SheepdogStrategy {
 public:
  RoutedStrategy(SheepdogConfig config, const GridMap& map, RoutedParams params = {});

  void observe_sheep(const std::vector<Vec2>& positions) override;
  SheepdogStep step(const Vec2& p_s, const Vec2& c_F, double t) override;
  void restore(Phase phase, std::size_t waypoint) override;
  Phase phase() const override { return phase_; }
  std::size_t waypoint() const override { return segment_ + 1; }
  const SheepdogConfig& config() const override { return config_; }

  /// The direction c_F should move in now: along the current segment, pulled back onto it.
  Vec2 wanted_direction(const Vec2& c_F) const;
  /// The path pushed along: waypoints with the goal in place of the last one.
  const std::vector<Vec2>& path() const { return path_; }

 private:
  void advance(const Vec2& c_F, SheepdogStep& out);
  bool stalled(const Vec2& c_F, bool have_point, double t, SheepdogStep& out);
  Vec2 position(const Vec2& p_s, const Vec2& c_F, const Vec2& target, double t);
  double remaining(const Vec2& c_F) const;
  double push_speed() const;

  SheepdogConfig config_;
  const GridMap& map_;
  RoutedParams p_;
  std::vector<Vec2> path_;
  std::size_t segment_ = 0;  // pushing from path_[segment_] towards path_[segment_ + 1]
  Phase phase_ = Phase::Positioning;
  std::vector<Vec2> route_;  // the dog's current A* route, target last
  double planned_at_ = -1.0;
  Vec2 planned_for_{0.0, 0.0};
  double blocked_since_ = -1.0;
  double best_remaining_ = 0.0;
  double best_at_ = 0.0;
  double distortion_ = 0.0;  // of the positions last observed
};

}  // namespace herd
