// The 0.1 m grid map of MODEL.md section 4: black, grey and white cells.
#pragma once

#include "herd/geometry.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace herd {

constexpr double kCellSize = 0.1;  ///< grid resolution, metres

/// True when x is an integer multiple of kCellSize (to within 1e-9 m).
bool on_grid(double x);

enum class Colour : std::uint8_t { White, Grey, Black };

const char* to_string(Colour c);

/// Cell Omega_g[i, j] = Omega(x0 + 0.1 i, y0 + 0.1 j, 0.1, 0.1).
struct CellIndex {
  int i = 0;
  int j = 0;
  bool operator==(const CellIndex& o) const { return i == o.i && j == o.j; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

class GridMap {
 public:
  /// arena and obstacles must lie on the grid (the scenario loader checks); eps is the margin, metres.
  GridMap(const Rect& arena, std::vector<Rect> obstacles, double eps);

  int nx() const { return nx_; }  ///< cells along x
  int ny() const { return ny_; }  ///< cells along y
  bool in_range(CellIndex c) const;
  /// Colour of an in-range cell; out-of-range cells are reported Black.
  Colour colour(CellIndex c) const;
  bool is_white(CellIndex c) const { return colour(c) == Colour::White; }
  Vec2 centre(CellIndex c) const;
  /// The cell that holds p (floor on both axes; the far arena edge belongs to the last cell),
  /// or nullopt when p lies outside the arena.
  std::optional<CellIndex> cell_of(const Vec2& p) const;
  /// True when p lies outside the arena or inside a black cell (strict interior of an obstacle).
  bool is_blocked(const Vec2& p) const;
  /// Distance from p to the nearest obstacle (infinity when there is none), metres.
  double clearance(const Vec2& p) const;

  const Rect& arena() const { return arena_; }
  const std::vector<Rect>& obstacles() const { return obstacles_; }
  double eps() const { return eps_; }

 private:
  Rect arena_;
  std::vector<Rect> obstacles_;
  double eps_;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<Colour> cells_;  // row-major: index j * nx + i
};

}  // namespace herd
