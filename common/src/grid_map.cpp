// The 0.1 m grid map of MODEL.md section 4: colours each cell black, grey or white.
#include "herd/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace herd {

namespace {

constexpr double kDmPerMetre = 10.0;  // 1 / kCellSize, kept exact

// Tolerance of the colouring tests in decimetres (1e-9 m), so that a cell merely touching a
// grown obstacle or the edge margin is not coloured grey by rounding noise.
constexpr double kTolDm = 1e-8;

// Metres -> whole decimetres; only used on values the loader has checked to lie on the grid.
long long to_dm(double x) { return std::llround(x * kDmPerMetre); }

// An obstacle in whole decimetres relative to the arena's lower-left corner, so that the
// colouring compares integers (and eps, in decimetres, only where it has to).
struct DmRect {
  long long xlo, ylo, xhi, yhi;
};

DmRect to_dm_rect(const Rect& r, const Rect& arena) {
  const long long ax = to_dm(arena.x), ay = to_dm(arena.y);
  const long long x = to_dm(r.x) - ax, y = to_dm(r.y) - ay;
  return {x, y, x + to_dm(r.l), y + to_dm(r.w)};
}

// The nearest doubles to a grid rectangle's edges: x + l in floating point can overshoot
// (0.4 + 0.2 > 0.6), which would put a point on the far edge strictly inside.
struct Edges {
  double xlo, ylo, xhi, yhi;
};

Edges grid_edges(const Rect& r) {
  const long long x = to_dm(r.x), y = to_dm(r.y);
  return {x / kDmPerMetre, y / kDmPerMetre, (x + to_dm(r.l)) / kDmPerMetre,
          (y + to_dm(r.w)) / kDmPerMetre};
}

// Open intervals (lo, lo + 1) and (glo, ghi) overlap by more than the tolerance.
bool meets(long long lo, double glo, double ghi) {
  return static_cast<double>(lo) < ghi - kTolDm && static_cast<double>(lo + 1) > glo + kTolDm;
}

bool cell_inside(long long i, long long j, const DmRect& o) {
  return o.xlo <= i && i + 1 <= o.xhi && o.ylo <= j && j + 1 <= o.yhi;
}

bool cell_meets_grown(long long i, long long j, const DmRect& o, double eps_dm) {
  return meets(i, o.xlo - eps_dm, o.xhi + eps_dm) && meets(j, o.ylo - eps_dm, o.yhi + eps_dm);
}

bool cell_in_margin(long long i, long long j, int nx, int ny, double eps_dm) {
  const auto near_edge = [eps_dm](long long k, int n) {
    return static_cast<double>(k) < eps_dm - kTolDm ||
           static_cast<double>(k + 1) > n - eps_dm + kTolDm;
  };
  return near_edge(i, nx) || near_edge(j, ny);
}

// eps on the grid is kept exact, so that the usual margins (0.8 m, ...) compare as integers.
double eps_in_dm(double eps) {
  return on_grid(eps) ? static_cast<double>(to_dm(eps)) : eps * kDmPerMetre;
}

// Index of the cell holding coordinate t (decimetres from the arena's corner): boundary
// values that are whole decimetres up to rounding belong to the cell above them.
int floor_cell(double t, int n) {
  const double r = std::round(t);
  const double k = std::abs(t - r) < kTolDm ? r : std::floor(t);
  return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(n - 1)));
}

}  // namespace

bool on_grid(double x) {
  const double t = x * kDmPerMetre;
  return std::isfinite(t) && std::abs(t - std::round(t)) <= kTolDm;
}

const char* to_string(Colour c) {
  switch (c) {
    case Colour::White: return "white";
    case Colour::Grey: return "grey";
    case Colour::Black: return "black";
  }
  return "unknown";
}

GridMap::GridMap(const Rect& arena, std::vector<Rect> obstacles, double eps)
    : arena_(arena), obstacles_(std::move(obstacles)), eps_(eps) {
  nx_ = static_cast<int>(std::max(0LL, to_dm(arena_.l)));
  ny_ = static_cast<int>(std::max(0LL, to_dm(arena_.w)));
  std::vector<DmRect> obs;
  obs.reserve(obstacles_.size());
  for (const Rect& r : obstacles_) obs.push_back(to_dm_rect(r, arena_));
  const double eps_dm = eps_in_dm(eps_);

  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), Colour::White);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      Colour c = cell_in_margin(i, j, nx_, ny_, eps_dm) ? Colour::Grey : Colour::White;
      for (const DmRect& o : obs) {
        if (cell_inside(i, j, o)) {
          c = Colour::Black;
          break;
        }
        if (cell_meets_grown(i, j, o, eps_dm)) c = Colour::Grey;
      }
      cells_[static_cast<std::size_t>(j) * nx_ + i] = c;
    }
  }
}

bool GridMap::in_range(CellIndex c) const { return c.i >= 0 && c.i < nx_ && c.j >= 0 && c.j < ny_; }

Colour GridMap::colour(CellIndex c) const {
  if (!in_range(c)) return Colour::Black;
  return cells_[static_cast<std::size_t>(c.j) * nx_ + c.i];
}

Vec2 GridMap::centre(CellIndex c) const {
  // Dividing odd half-cell counts by 20 rounds once, so 2.05 comes out as the double 2.05.
  return {arena_.x + (2.0 * c.i + 1.0) / 20.0, arena_.y + (2.0 * c.j + 1.0) / 20.0};
}

std::optional<CellIndex> GridMap::cell_of(const Vec2& p) const {
  if (nx_ == 0 || ny_ == 0) return std::nullopt;
  const Edges a = grid_edges(arena_);
  const bool inside = p.x() >= a.xlo && p.x() <= a.xhi && p.y() >= a.ylo && p.y() <= a.yhi;
  if (!inside) return std::nullopt;
  return CellIndex{floor_cell((p.x() - arena_.x) * kDmPerMetre, nx_),
                   floor_cell((p.y() - arena_.y) * kDmPerMetre, ny_)};
}

bool GridMap::is_blocked(const Vec2& p) const {
  const Edges a = grid_edges(arena_);
  if (!(p.x() >= a.xlo && p.x() <= a.xhi && p.y() >= a.ylo && p.y() <= a.yhi)) return true;
  for (const Rect& r : obstacles_) {
    const Edges o = grid_edges(r);
    if (p.x() > o.xlo && p.x() < o.xhi && p.y() > o.ylo && p.y() < o.yhi) return true;
  }
  return false;
}

double GridMap::clearance(const Vec2& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Rect& o : obstacles_) best = std::min(best, distance_to_rect(p, o));
  return best;
}

}  // namespace herd
