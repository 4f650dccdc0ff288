// The `routed` sheepdog: its own A* to a reachable pushing point, then continuous pushing along the path.
#pragma once

#include "herd/grid_map.hpp"
#include "herd/routed_field.hpp"
#include "herd/routed_geometry.hpp"
#include "herd/sheepdog_strategy.hpp"

#include <optional>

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

  /// The formation's potential (distance to the goal where its disc fits), which every push descends.
  const FormationField& field() const { return field_; }
  /// The path pushed along: waypoints with the goal in place of the last one.
  const std::vector<Vec2>& path() const { return path_; }

 private:
  void advance(const Vec2& c_F, SheepdogStep& out);
  std::optional<Phase> ended(const Vec2& c_F, bool have_push, double t, SheepdogStep& out);
  void refresh_reach(const Vec2& p_s, const Vec2& c_F, double t);
  Vec2 drive(const Vec2& p_s, const Vec2& c_F, const PushChoice& push, double t, SheepdogStep& out);
  Vec2 position(const Vec2& p_s, const Vec2& c_F, const Vec2& target, double solid, double t);
  double push_speed(double r, double t) const;

  SheepdogConfig config_;
  const GridMap& map_;
  RoutedParams p_;
  FormationField field_;
  std::vector<Vec2> path_;
  std::size_t segment_ = 0;  // the waypoint reported is path_[segment_ + 1]
  Phase phase_ = Phase::Positioning;
  std::vector<Vec2> route_;  // the dog's current A* route, target last
  double planned_at_ = -1.0;
  Vec2 planned_for_{0.0, 0.0};
  DogReach outside_, around_;  // where the dog can go outside the sensing disc / the formation's disc
  double reached_at_ = -1.0;
  Vec2 reached_for_{0.0, 0.0};
  bool pushing_ = false;
  bool staging_ = false;     // positioning towards a radial push's staging point
  Vec2 push_dir_{0.0, 0.0};    // the push in force while pushing_
  double pushed_at_ = 0.0;     // when push_dir_ was last set
  double push_began_ = 0.0;    // when the push in force began
  double blocked_since_ = -1.0;
  double best_potential_ = 0.0;
  double best_at_ = 0.0;
  double distortion_ = 0.0;  // of the positions last observed
  std::vector<Vec2> sheep_;  // the positions last observed
};

}  // namespace herd
