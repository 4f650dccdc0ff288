// A* over the white cells (MODEL.md section 5) and the waypoint loop (section 6).
#pragma once

#include "herd/grid_map.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace herd {

enum class PlanFailure { StartNotWhite, GoalNotWhite, NoPath };

const char* to_string(PlanFailure f);

class PlanError : public std::runtime_error {
 public:
  PlanError(PlanFailure failure, const std::string& message)
      : std::runtime_error(message), failure_(failure) {}
  PlanFailure failure() const { return failure_; }

 private:
  PlanFailure failure_;
};

/// Optimal 8-connected path over white cells, start and goal included. Moves cost 0.1 and
/// 0.1*sqrt(2); a diagonal move needs both cells it cuts past to be white; Euclidean heuristic.
/// Ties are broken deterministically. Throws PlanError.
std::vector<CellIndex> astar(const GridMap& map, CellIndex start, CellIndex goal);

/// Length of a cell path, metres (0.1 per straight move, 0.1*sqrt(2) per diagonal one).
double path_length(const std::vector<CellIndex>& path);

/// True when every cell the segment between the centres of a and b passes through is white
/// (exact grid traversal; a segment through a cell corner touches all cells at that corner).
bool segment_clear(const GridMap& map, CellIndex a, CellIndex b);

/// The waypoint loop of MODEL.md section 6. The first waypoint is path.front(), the last path.back().
std::vector<CellIndex> make_waypoints(const GridMap& map, const std::vector<CellIndex>& path);

struct Plan {
  std::vector<CellIndex> path;       ///< A* cells, start first
  double path_length_m = 0.0;        ///< metres
  std::vector<CellIndex> waypoints;  ///< subset of path, start first, goal last
};

/// Plans from the cell holding `start` to the cell holding `goal`. Throws PlanError
/// (StartNotWhite / GoalNotWhite also when the point is outside the arena).
Plan make_plan(const GridMap& map, const Vec2& start, const Vec2& goal);

}  // namespace herd
