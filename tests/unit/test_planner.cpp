// Unit tests of the planner: A* lengths and corner rule, failures, segment_clear and the waypoint loop.
#include "herd/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <queue>
#include <string>
#include <vector>

namespace herd {
namespace {

const double kRoot2 = std::sqrt(2.0);

// A text map from tests/resources/maps: the first line is the top row, '#' is an obstacle cell.
GridMap load_text_map(const std::string& name, double eps) {
  std::ifstream in(std::string(HERD_TEST_RESOURCES) + "/maps/" + name);
  EXPECT_TRUE(in.good()) << "cannot open " << name;
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(line);
  const int ny = static_cast<int>(rows.size());
  const int nx = ny > 0 ? static_cast<int>(rows[0].size()) : 0;
  std::vector<Rect> obstacles;
  for (int r = 0; r < ny; ++r)
    for (int i = 0; i < nx; ++i)
      if (rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)] == '#')
        obstacles.push_back({0.1 * i, 0.1 * (ny - 1 - r), 0.1, 0.1});
  return GridMap({0.0, 0.0, 0.1 * nx, 0.1 * ny}, obstacles, eps);
}

std::vector<CellIndex> straight_run(CellIndex from, int di, int dj, int steps) {
  std::vector<CellIndex> cells{from};
  for (int k = 0; k < steps; ++k) cells.push_back({cells.back().i + di, cells.back().j + dj});
  return cells;
}

// Independent reference for optimality: plain Dijkstra under the same move rules.
double dijkstra_length(const GridMap& m, CellIndex s, CellIndex t) {
  const int nx = m.nx();
  std::vector<double> d(static_cast<std::size_t>(nx * m.ny()), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[static_cast<std::size_t>(s.j * nx + s.i)] = 0.0;
  q.push({0.0, s.j * nx + s.i});
  while (!q.empty()) {
    const auto [du, u] = q.top();
    q.pop();
    if (du > d[static_cast<std::size_t>(u)]) continue;
    const CellIndex c{u % nx, u / nx};
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const CellIndex v{c.i + di, c.j + dj};
        if ((di == 0 && dj == 0) || !m.is_white(v)) continue;
        if (di != 0 && dj != 0 && !(m.is_white({c.i + di, c.j}) && m.is_white({c.i, c.j + dj})))
          continue;
        const double dv = du + ((di != 0 && dj != 0) ? 0.1 * kRoot2 : 0.1);
        double& best = d[static_cast<std::size_t>(v.j * nx + v.i)];
        if (dv < best - 1e-12) {
          best = dv;
          q.push({dv, v.j * nx + v.i});
        }
      }
  }
  return d[static_cast<std::size_t>(t.j * nx + t.i)];
}

// A path is valid when it is white, 8-connected and never squeezes a diagonal past a corner.
void expect_valid_path(const GridMap& m, const std::vector<CellIndex>& p) {
  for (const CellIndex& c : p) EXPECT_TRUE(m.is_white(c)) << c.i << ", " << c.j;
  for (std::size_t k = 1; k < p.size(); ++k) {
    const int di = p[k].i - p[k - 1].i, dj = p[k].j - p[k - 1].j;
    EXPECT_TRUE(std::abs(di) <= 1 && std::abs(dj) <= 1 && (di != 0 || dj != 0)) << "step " << k;
    if (di != 0 && dj != 0) {
      EXPECT_TRUE(m.is_white({p[k - 1].i + di, p[k - 1].j}));
      EXPECT_TRUE(m.is_white({p[k - 1].i, p[k - 1].j + dj}));
    }
  }
}

// Waypoints are path cells in path order, from the start to the goal, each leg clear.
void expect_valid_waypoints(const GridMap& m, const std::vector<CellIndex>& path,
                            const std::vector<CellIndex>& wp) {
  ASSERT_GE(wp.size(), 2u);
  EXPECT_EQ(wp.front(), path.front());
  EXPECT_EQ(wp.back(), path.back());
  std::size_t at = 0;
  for (const CellIndex& w : wp) {
    while (at < path.size() && path[at] != w) ++at;
    EXPECT_LT(at, path.size()) << "waypoint (" << w.i << ", " << w.j << ") not on the path in order";
  }
  for (std::size_t k = 1; k < wp.size(); ++k) EXPECT_TRUE(segment_clear(m, wp[k - 1], wp[k])) << k;
}

// Arena 2 x 2 with eps 0.1: the margin leaves cells 1..18 white on both axes.
GridMap open_map() { return GridMap({0.0, 0.0, 2.0, 2.0}, {}, 0.1); }

GridMap open_field() {
  return GridMap({0.0, 0.0, 15.0, 15.0},
                 {{3, 4, 2, 4}, {7, 1, 1.5, 5}, {6, 9, 4, 1.5}, {11, 5, 1.5, 3.5}}, 0.8);
}

GridMap corridor() {
  return GridMap({0.0, 0.0, 15.0, 15.0}, {{7, 0, 0.5, 6.5}, {7, 8.5, 0.5, 6.5}, {10, 9.5, 4, 0.4}},
                 0.8);
}

TEST(PlanFailure, Names) {
  EXPECT_STREQ(to_string(PlanFailure::StartNotWhite), "start not white");
  EXPECT_STREQ(to_string(PlanFailure::GoalNotWhite), "goal not white");
  EXPECT_STREQ(to_string(PlanFailure::NoPath), "no path");
}

TEST(PathLength, CountsStraightAndDiagonalMoves) {
  EXPECT_DOUBLE_EQ(path_length({}), 0.0);
  EXPECT_DOUBLE_EQ(path_length({{3, 3}}), 0.0);
  EXPECT_NEAR(path_length({{0, 0}, {1, 0}, {2, 1}, {2, 2}, {1, 3}}), 0.2 + 0.2 * kRoot2, 1e-12);
}

TEST(AStar, StraightInAnOpenGrid) {
  const auto p = astar(open_map(), {1, 1}, {11, 1});
  ASSERT_EQ(p.size(), 11u);
  EXPECT_EQ(p, straight_run({1, 1}, 1, 0, 10));
  EXPECT_NEAR(path_length(p), 1.0, 1e-12);
}

TEST(AStar, DiagonalInAnOpenGrid) {
  const auto p = astar(open_map(), {1, 1}, {11, 11});
  EXPECT_EQ(p, straight_run({1, 1}, 1, 1, 10));
  EXPECT_NEAR(path_length(p), kRoot2, 1e-12);
  const auto back = astar(open_map(), {18, 18}, {1, 1});
  EXPECT_EQ(back.size(), 18u);
  EXPECT_NEAR(path_length(back), 1.7 * kRoot2, 1e-12);
}

TEST(AStar, MixedMovesInAnOpenGrid) {
  // 10 along x, 4 along y: 4 diagonals and 6 straight moves.
  const GridMap m = open_map();
  const auto p = astar(m, {1, 1}, {11, 5});
  EXPECT_EQ(p.size(), 11u);
  EXPECT_NEAR(path_length(p), 0.6 + 0.4 * kRoot2, 1e-12);
  expect_valid_path(m, p);
  EXPECT_EQ(p.front(), (CellIndex{1, 1}));
  EXPECT_EQ(p.back(), (CellIndex{11, 5}));
}

TEST(AStar, StartEqualsGoalIsOneCell) {
  const auto p = astar(open_map(), {5, 7}, {5, 7});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], (CellIndex{5, 7}));
  EXPECT_DOUBLE_EQ(path_length(p), 0.0);
}

TEST(AStar, IsDeterministic) {
  const GridMap m = open_field();
  EXPECT_EQ(astar(m, {20, 20}, {130, 130}), astar(m, {20, 20}, {130, 130}));
}

TEST(AStar, DiagonalPastOneBlackCellIsRefused) {
  // 2 x 2 cells, (1, 0) black: (0,0) -> (1,1) would cut past it, so the path goes round: 0.2.
  const GridMap m({0.0, 0.0, 0.2, 0.2}, {{0.1, 0.0, 0.1, 0.1}}, 0.0);
  const auto p = astar(m, {0, 0}, {1, 1});
  EXPECT_EQ(p, (std::vector<CellIndex>{{0, 0}, {0, 1}, {1, 1}}));
  EXPECT_NEAR(path_length(p), 0.2, 1e-12);
  const GridMap free({0.0, 0.0, 0.2, 0.2}, {}, 0.0);
  EXPECT_NEAR(path_length(astar(free, {0, 0}, {1, 1})), 0.1 * kRoot2, 1e-12);
}

TEST(AStar, DiagonalPastAGreyCellIsRefused) {
  // Small map of the grid tests: (3, 3) is grey, (2, 2) white, so (2,3) -> (3,2) goes round.
  const GridMap m({0.0, 0.0, 1.0, 1.0}, {{0.4, 0.4, 0.2, 0.2}}, 0.1);
  ASSERT_EQ(m.colour({3, 3}), Colour::Grey);
  const auto p = astar(m, {2, 3}, {3, 2});
  EXPECT_EQ(p, (std::vector<CellIndex>{{2, 3}, {2, 2}, {3, 2}}));
  EXPECT_NEAR(path_length(p), 0.2, 1e-12);
}

TEST(AStar, RingRoundABlackCentre) {
  // 3 x 3 cells with the centre black: every diagonal cuts past the centre, so 4 straight moves
  // (a corner-cutting path would be 0.2 + 0.1 sqrt 2).
  const GridMap m({0.0, 0.0, 0.3, 0.3}, {{0.1, 0.1, 0.1, 0.1}}, 0.0);
  const auto p = astar(m, {0, 0}, {2, 2});
  EXPECT_EQ(p.size(), 5u);
  EXPECT_NEAR(path_length(p), 0.4, 1e-12);
  expect_valid_path(m, p);
}

TEST(AStar, WallWithAGapAtTheTop) {
  // wall_gap.txt: 7 x 5, column 3 black for j = 0..3. (3, 4) can only be entered from (2, 4)
  // and left to (4, 4) (the diagonals cut past (3, 3)): octile (0,0)->(2,4) = 0.2 + 0.2 sqrt 2,
  // twice, plus 0.2 across the top: 0.6 + 0.4 sqrt 2.
  const GridMap m = load_text_map("wall_gap.txt", 0.0);
  ASSERT_EQ(m.nx(), 7);
  ASSERT_EQ(m.ny(), 5);
  ASSERT_EQ(m.colour({3, 3}), Colour::Black);
  const auto p = astar(m, {0, 0}, {6, 0});
  EXPECT_NEAR(path_length(p), 0.6 + 0.4 * kRoot2, 1e-12);
  expect_valid_path(m, p);
  EXPECT_NE(std::find(p.begin(), p.end(), CellIndex{2, 4}), p.end());
  EXPECT_NE(std::find(p.begin(), p.end(), CellIndex{4, 4}), p.end());
}

TEST(AStar, WallAcrossTheMapGivesNoPath) {
  const GridMap m({0.0, 0.0, 1.0, 1.0}, {{0.5, 0.0, 0.1, 1.0}}, 0.0);
  try {
    astar(m, {1, 5}, {8, 5});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::NoPath);
  }
}

TEST(AStar, DiagonalGapInAWallGivesNoPath) {
  // Two wall halves meet at the corner (0.6, 0.5); the only way through, (5,5) -> (6,4),
  // squeezes past (5, 4) and (6, 5), both black.
  const GridMap m({0.0, 0.0, 1.0, 1.0}, {{0.5, 0.0, 0.1, 0.5}, {0.6, 0.5, 0.1, 0.5}}, 0.0);
  ASSERT_TRUE(m.is_white({5, 5}));
  ASSERT_TRUE(m.is_white({6, 4}));
  EXPECT_THROW(
      {
        try {
          astar(m, {1, 5}, {8, 5});
        } catch (const PlanError& e) {
          EXPECT_EQ(e.failure(), PlanFailure::NoPath);
          throw;
        }
      },
      PlanError);
}

TEST(AStar, StartNotWhite) {
  const GridMap m = open_map();
  try {
    astar(m, {0, 5}, {5, 5});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::StartNotWhite);
    EXPECT_STREQ(e.what(), "start cell (0, 5) at (0.05, 0.55) is grey");
  }
}

TEST(AStar, GoalNotWhite) {
  const GridMap m({0.0, 0.0, 1.0, 1.0}, {{0.4, 0.4, 0.2, 0.2}}, 0.1);
  try {
    astar(m, {1, 1}, {4, 5});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::GoalNotWhite);
    EXPECT_STREQ(e.what(), "goal cell (4, 5) at (0.45, 0.55) is black");
  }
}

TEST(AStar, OutOfRangeStart) {
  try {
    astar(open_map(), {-1, 3}, {5, 5});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::StartNotWhite);
    EXPECT_NE(std::string(e.what()).find("(-1, 3)"), std::string::npos);
  }
}

TEST(SegmentClear, DiagonalThroughACornerTouchesAllFourCells) {
  const GridMap free({0.0, 0.0, 0.2, 0.2}, {}, 0.0);
  EXPECT_TRUE(segment_clear(free, {0, 0}, {1, 1}));
  const GridMap m({0.0, 0.0, 0.2, 0.2}, {{0.1, 0.0, 0.1, 0.1}}, 0.0);  // (1, 0) black
  EXPECT_FALSE(segment_clear(m, {0, 0}, {1, 1}));
  EXPECT_FALSE(segment_clear(m, {1, 1}, {0, 0}));
  EXPECT_FALSE(segment_clear(m, {0, 1}, {1, 0}));  // ends on the black cell itself
}

TEST(SegmentClear, ShallowSegmentThroughACorner) {
  // (0,0) -> (3,1): centres (0.05,0.05) -> (0.35,0.15) pass exactly through the corner
  // (0.2, 0.1), so (2, 0) and (1, 1) count besides (0,0), (1,0), (2,1), (3,1).
  const Rect arena{0.0, 0.0, 0.4, 0.2};
  EXPECT_TRUE(segment_clear(GridMap(arena, {}, 0.0), {0, 0}, {3, 1}));
  EXPECT_FALSE(segment_clear(GridMap(arena, {{0.2, 0.0, 0.1, 0.1}}, 0.0), {0, 0}, {3, 1}));
  EXPECT_FALSE(segment_clear(GridMap(arena, {{0.1, 0.1, 0.1, 0.1}}, 0.0), {3, 1}, {0, 0}));
  EXPECT_TRUE(segment_clear(GridMap(arena, {{0.3, 0.0, 0.1, 0.1}}, 0.0), {0, 0}, {3, 1}));
  EXPECT_TRUE(segment_clear(GridMap(arena, {{0.0, 0.1, 0.1, 0.1}}, 0.0), {0, 0}, {3, 1}));
}

TEST(SegmentClear, SegmentMissingCorners) {
  // (0,0) -> (2,1): centres (0.05,0.05) -> (0.25,0.15) cross y = 0.1 at x = 0.15, inside column 1:
  // cells (0,0), (1,0), (1,1), (2,1) and no others.
  const Rect arena{0.0, 0.0, 0.3, 0.2};
  EXPECT_TRUE(segment_clear(GridMap(arena, {{0.0, 0.1, 0.1, 0.1}}, 0.0), {0, 0}, {2, 1}));
  EXPECT_TRUE(segment_clear(GridMap(arena, {{0.2, 0.0, 0.1, 0.1}}, 0.0), {0, 0}, {2, 1}));
  EXPECT_FALSE(segment_clear(GridMap(arena, {{0.1, 0.0, 0.1, 0.1}}, 0.0), {0, 0}, {2, 1}));
  EXPECT_FALSE(segment_clear(GridMap(arena, {{0.1, 0.1, 0.1, 0.1}}, 0.0), {2, 1}, {0, 0}));
}

TEST(SegmentClear, VerticalAndHorizontal) {
  const GridMap m({0.0, 0.0, 0.5, 0.5}, {{0.2, 0.2, 0.1, 0.1}}, 0.0);  // (2, 2) black
  EXPECT_FALSE(segment_clear(m, {2, 0}, {2, 4}));
  EXPECT_FALSE(segment_clear(m, {2, 4}, {2, 0}));
  EXPECT_TRUE(segment_clear(m, {1, 0}, {1, 4}));
  EXPECT_FALSE(segment_clear(m, {0, 2}, {4, 2}));
  EXPECT_TRUE(segment_clear(m, {0, 3}, {4, 3}));
  EXPECT_TRUE(segment_clear(m, {3, 3}, {3, 3}));
}

TEST(Waypoints, StraightPathKeepsOnlyTheEnds) {
  const GridMap m({0.0, 0.0, 1.0, 1.0}, {}, 0.0);
  const auto path = straight_run({1, 1}, 1, 0, 7);
  EXPECT_EQ(make_waypoints(m, path), (std::vector<CellIndex>{{1, 1}, {8, 1}}));
}

TEST(Waypoints, OpenGridMixedPathKeepsOnlyTheEnds) {
  const GridMap m = open_map();
  const auto path = astar(m, {1, 1}, {11, 5});
  EXPECT_EQ(make_waypoints(m, path), (std::vector<CellIndex>{{1, 1}, {11, 5}}));
}

TEST(Waypoints, ShortPaths) {
  const GridMap m({0.0, 0.0, 1.0, 1.0}, {}, 0.0);
  EXPECT_TRUE(make_waypoints(m, {}).empty());
  EXPECT_EQ(make_waypoints(m, {{3, 3}}), (std::vector<CellIndex>{{3, 3}}));
  EXPECT_EQ(make_waypoints(m, {{3, 3}, {4, 4}}), (std::vector<CellIndex>{{3, 3}, {4, 4}}));
}

TEST(Waypoints, LShapedPathKeepsTheCorner) {
  // l_shape.txt: 10 x 10, cells i >= 2, j <= 7 black. Path (1,1) up to (1,8), then right to (8,8).
  // From (8,8) every cell of row 8 is visible; (1,7) is not (the segment crosses (2,7)), so the
  // loop keeps S[k+1] = (1,8); from there the rest of column 1 is visible.
  const GridMap m = load_text_map("l_shape.txt", 0.0);
  ASSERT_EQ(m.colour({2, 7}), Colour::Black);
  ASSERT_EQ(m.colour({2, 8}), Colour::White);
  std::vector<CellIndex> path = straight_run({1, 1}, 0, 1, 7);
  for (int i = 2; i <= 8; ++i) path.push_back({i, 8});
  const std::vector<CellIndex> expected{{1, 1}, {1, 8}, {8, 8}};
  EXPECT_EQ(make_waypoints(m, path), expected);
  // A* finds exactly this path: the diagonal (1,7) -> (2,8) would cut past (2,7).
  const auto found = astar(m, {1, 1}, {8, 8});
  EXPECT_EQ(found, path);
  EXPECT_NEAR(path_length(found), 1.4, 1e-12);
  EXPECT_EQ(make_plan(m, {0.15, 0.15}, {0.85, 0.85}).waypoints, expected);
}

TEST(MakePlan, OutsideTheArena) {
  const GridMap m = open_field();
  try {
    make_plan(m, {-1.0, 2.0}, {13.0, 13.0});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::StartNotWhite);
    EXPECT_NE(std::string(e.what()).find("outside the arena"), std::string::npos) << e.what();
  }
  try {
    make_plan(m, {2.0, 2.0}, {13.0, 15.5});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::GoalNotWhite);
    EXPECT_NE(std::string(e.what()).find("outside the arena"), std::string::npos) << e.what();
  }
}

TEST(MakePlan, NamesTheCellAndItsColour) {
  // Obstacle [2.5, 2, 1, 1] grown by 0.8 reaches x = 1.7, so cell (20, 20) is grey.
  const GridMap m({0.0, 0.0, 15.0, 15.0}, {{2.5, 2.0, 1.0, 1.0}}, 0.8);
  try {
    make_plan(m, {2.0, 2.0}, {13.0, 13.0});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::StartNotWhite);
    EXPECT_STREQ(e.what(), "start cell (20, 20) at (2.05, 2.05) is grey");
  }
  try {
    make_plan(m, {13.0, 13.0}, {3.0, 2.5});
    FAIL() << "expected PlanError";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.failure(), PlanFailure::GoalNotWhite);
    EXPECT_STREQ(e.what(), "goal cell (30, 25) at (3.05, 2.55) is black");
  }
}

TEST(MakePlan, OpenFieldLayout) {
  const GridMap m = open_field();
  const Plan plan = make_plan(m, {2.0, 2.0}, {13.0, 13.0});
  EXPECT_EQ(plan.path.front(), (CellIndex{20, 20}));
  EXPECT_EQ(plan.path.back(), (CellIndex{130, 130}));
  EXPECT_GT(plan.path_length_m, 15.556);
  EXPECT_LT(plan.path_length_m, 20.0);
  EXPECT_DOUBLE_EQ(plan.path_length_m, path_length(plan.path));
  EXPECT_NEAR(plan.path_length_m, dijkstra_length(m, {20, 20}, {130, 130}), 1e-9);
  expect_valid_path(m, plan.path);
  expect_valid_waypoints(m, plan.path, plan.waypoints);
  std::cout << "open_field: path " << plan.path_length_m << " m, " << plan.path.size()
            << " cells, " << plan.waypoints.size() << " waypoints\n";
}

TEST(MakePlan, CorridorLayoutGoesThroughTheGap) {
  const GridMap m = corridor();
  const Plan plan = make_plan(m, {2.0, 3.0}, {12.0, 12.0});
  EXPECT_EQ(plan.path.front(), (CellIndex{20, 30}));
  EXPECT_EQ(plan.path.back(), (CellIndex{120, 120}));
  EXPECT_NEAR(plan.path_length_m, dijkstra_length(m, {20, 30}, {120, 120}), 1e-9);
  expect_valid_path(m, plan.path);
  expect_valid_waypoints(m, plan.path, plan.waypoints);
  int in_wall_band = 0;
  for (const CellIndex& c : plan.path) {
    const Vec2 p = m.centre(c);
    if (p.x() < 7.0 || p.x() > 7.5) continue;
    ++in_wall_band;
    EXPECT_GT(p.y(), 7.3) << c.i << ", " << c.j;
    EXPECT_LT(p.y(), 7.7) << c.i << ", " << c.j;
  }
  EXPECT_GE(in_wall_band, 5);  // at least the cells with centres 7.05 .. 7.45
  // The straight legs between waypoints cross the wall band inside the gap as well.
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Vec2 a = m.centre(plan.waypoints[k - 1]), b = m.centre(plan.waypoints[k]);
    for (int s = 0; s <= 1000; ++s) {
      const Vec2 q = a + (b - a) * (s / 1000.0);
      if (q.x() < 7.0 || q.x() > 7.5) continue;
      EXPECT_GT(q.y(), 7.3);
      EXPECT_LT(q.y(), 7.7);
    }
  }
  std::cout << "corridor: path " << plan.path_length_m << " m, " << plan.path.size() << " cells, "
            << plan.waypoints.size() << " waypoints\n";
}

}  // namespace
}  // namespace herd
