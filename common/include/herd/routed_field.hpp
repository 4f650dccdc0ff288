// The `routed` sheepdog's maps: how far c_F is from the goal around obstacles, where the dog can go.
#pragma once

#include "herd/grid_map.hpp"

#include <cstdint>
#include <vector>

namespace herd {

/// Distance to the goal for c_F, over the cells where the formation's disc (radius R_F) fits, a
/// cell nearer than R_F + wall_band to an obstacle or edge costing up to 1 + wall_cost times more
/// (so the formation keeps off walls where it can). Built once per run: the goal does not move.
class FormationField {
 public:
  FormationField(const GridMap& map, const Vec2& goal, double R_F, double wall_band = 0.2, double wall_cost = 4.0);

  /// The potential c_F descends: the distance to the goal where the disc fits; beyond that, a
  /// value above every such distance that falls as the disc gets clear of what it overlaps, so a
  /// formation pressed into a wall is led out of it first. +inf outside the arena or in an obstacle.
  double potential(const Vec2& c_F) const;
  /// True when c_F is where the formation's disc fits (potential is a distance to the goal).
  bool fits(const Vec2& c_F) const;
  const Vec2& goal() const { return goal_; }
  /// free_distance at every cell's centre (index j * nx + i), computed once for the dog's reach too.
  const std::vector<double>& cell_free() const { return free_; }

 private:
  const GridMap& map_;
  double R_F_;
  Vec2 goal_;
  double outside_;                 // above every finite distance
  std::vector<double> free_;       // per cell
  std::vector<double> distance_;   // per cell, +inf where the disc does not fit
};

/// The cells the dog can reach from `from` without coming nearer than `clearance` to an obstacle
/// or edge, nor nearer than `keep_out` to c_F (a flood fill over the 0.1 m cells).
class DogReach {
 public:
  DogReach() = default;
  /// `cell_free`: free_distance at each cell's centre (FormationField::cell_free).
  DogReach(const GridMap& map, const std::vector<double>& cell_free, const Vec2& from, const Vec2& c_F,
           double keep_out, double clearance);
  bool reaches(const GridMap& map, const Vec2& p) const;
  bool empty() const { return cells_.empty(); }

 private:
  std::vector<std::uint8_t> cells_;
};

}  // namespace herd
