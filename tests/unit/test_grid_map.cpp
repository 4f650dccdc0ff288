// Unit tests of the grid map: on_grid, the black/grey/white colouring, cell lookup and clearance.
#include "herd/grid_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace herd {
namespace {

std::array<int, 3> count_colours(const GridMap& m) {
  std::array<int, 3> n{0, 0, 0};
  for (int j = 0; j < m.ny(); ++j)
    for (int i = 0; i < m.nx(); ++i) ++n[static_cast<std::size_t>(m.colour({i, j}))];
  return n;
}

// Arena 1 x 1, one 0.2 x 0.2 obstacle in the middle, eps 0.1:
// black = cells 4..5 squared (4); grey round the obstacle = cells 3..6 squared minus black (12);
// grey edge ring = 10*10 - 8*8 (36), disjoint from the former; white = 100 - 4 - 48 = 48.
GridMap small_map() { return GridMap({0.0, 0.0, 1.0, 1.0}, {{0.4, 0.4, 0.2, 0.2}}, 0.1); }

TEST(OnGrid, AcceptsMultiplesOfTheCellSize) {
  EXPECT_TRUE(on_grid(0.0));
  EXPECT_TRUE(on_grid(0.3));
  EXPECT_TRUE(on_grid(0.1 + 0.2));  // 0.30000000000000004: within 1e-9 m
  EXPECT_TRUE(on_grid(15.0));
  EXPECT_TRUE(on_grid(-2.7));
  EXPECT_TRUE(on_grid(7.3 + 5e-10));
}

TEST(OnGrid, RefusesOffGridValues) {
  EXPECT_FALSE(on_grid(0.05));
  EXPECT_FALSE(on_grid(0.35));
  EXPECT_FALSE(on_grid(7.3 + 1e-8));
  EXPECT_FALSE(on_grid(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(on_grid(std::numeric_limits<double>::infinity()));
}

TEST(Colour, Names) {
  EXPECT_STREQ(to_string(Colour::White), "white");
  EXPECT_STREQ(to_string(Colour::Grey), "grey");
  EXPECT_STREQ(to_string(Colour::Black), "black");
}

TEST(GridMap, SizeFromArena) {
  const GridMap m({0.0, 0.0, 15.0, 15.0}, {}, 0.8);
  EXPECT_EQ(m.nx(), 150);
  EXPECT_EQ(m.ny(), 150);
  const GridMap r({-0.5, 1.0, 0.6, 0.4}, {}, 0.1);
  EXPECT_EQ(r.nx(), 6);
  EXPECT_EQ(r.ny(), 4);
}

TEST(GridMap, SmallMapColourCounts) {
  const std::array<int, 3> n = count_colours(small_map());
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::White)], 48);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::Grey)], 48);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::Black)], 4);
}

TEST(GridMap, SmallMapObstacleCells) {
  const GridMap m = small_map();
  EXPECT_EQ(m.colour({4, 4}), Colour::Black);
  EXPECT_EQ(m.colour({5, 5}), Colour::Black);
  EXPECT_EQ(m.colour({4, 5}), Colour::Black);
  // [0.3, 0.4] meets the grown obstacle [0.3, 0.7] in its interior.
  EXPECT_EQ(m.colour({3, 3}), Colour::Grey);
  EXPECT_EQ(m.colour({6, 4}), Colour::Grey);
  EXPECT_EQ(m.colour({3, 6}), Colour::Grey);
  // [0.2, 0.3] only touches it at x = 0.3: white.
  EXPECT_EQ(m.colour({2, 4}), Colour::White);
  EXPECT_EQ(m.colour({7, 5}), Colour::White);
  EXPECT_EQ(m.colour({2, 2}), Colour::White);
}

TEST(GridMap, SmallMapEdgeMargin) {
  const GridMap m = small_map();
  EXPECT_EQ(m.colour({0, 5}), Colour::Grey);
  EXPECT_EQ(m.colour({9, 5}), Colour::Grey);
  EXPECT_EQ(m.colour({5, 0}), Colour::Grey);
  EXPECT_EQ(m.colour({5, 9}), Colour::Grey);
  EXPECT_EQ(m.colour({0, 0}), Colour::Grey);
  EXPECT_EQ(m.colour({1, 1}), Colour::White);
  EXPECT_EQ(m.colour({8, 8}), Colour::White);
  EXPECT_EQ(m.colour({1, 8}), Colour::White);
}

TEST(GridMap, OutOfRangeIsBlack) {
  const GridMap m = small_map();
  EXPECT_FALSE(m.in_range({-1, 0}));
  EXPECT_FALSE(m.in_range({10, 0}));
  EXPECT_FALSE(m.in_range({0, 10}));
  EXPECT_TRUE(m.in_range({9, 9}));
  EXPECT_EQ(m.colour({-1, 3}), Colour::Black);
  EXPECT_EQ(m.colour({3, 10}), Colour::Black);
  EXPECT_FALSE(m.is_white({10, 10}));
}

// Arena 2 x 2, obstacle [0.9, 0.9, 0.2, 0.2], eps 0.15 (off the grid):
// grown obstacle [0.75, 1.25] meets cells 7..12 (6 x 6 = 36, 4 black, 32 grey);
// margin: cell_lo < 0.15 gives cells 0, 1, cell_hi > 1.85 gives 18, 19, ring = 400 - 16*16 = 144;
// white = 400 - 4 - 32 - 144 = 220.
TEST(GridMap, OffGridEpsColouring) {
  const GridMap m({0.0, 0.0, 2.0, 2.0}, {{0.9, 0.9, 0.2, 0.2}}, 0.15);
  const std::array<int, 3> n = count_colours(m);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::Black)], 4);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::Grey)], 176);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::White)], 220);
  EXPECT_EQ(m.colour({1, 10}), Colour::Grey);
  EXPECT_EQ(m.colour({2, 10}), Colour::White);
  EXPECT_EQ(m.colour({7, 7}), Colour::Grey);
  EXPECT_EQ(m.colour({6, 10}), Colour::White);
  EXPECT_EQ(m.colour({18, 10}), Colour::Grey);
  EXPECT_EQ(m.colour({17, 10}), Colour::White);
}

TEST(GridMap, NoEpsGivesNoGrey) {
  const GridMap m({0.0, 0.0, 0.5, 0.5}, {{0.1, 0.1, 0.1, 0.2}}, 0.0);
  const std::array<int, 3> n = count_colours(m);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::Black)], 2);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::Grey)], 0);
  EXPECT_EQ(n[static_cast<std::size_t>(Colour::White)], 23);
  EXPECT_EQ(m.colour({1, 1}), Colour::Black);
  EXPECT_EQ(m.colour({1, 2}), Colour::Black);
  EXPECT_EQ(m.colour({0, 0}), Colour::White);
}

TEST(GridMap, OffsetArenaUsesItsOwnOrigin) {
  // Arena x in [-0.5, 0.1], y in [1.0, 1.4]; obstacle cell at x [-0.2, -0.1], y [1.1, 1.2].
  const GridMap m({-0.5, 1.0, 0.6, 0.4}, {{-0.2, 1.1, 0.1, 0.1}}, 0.0);
  EXPECT_EQ(m.colour({3, 1}), Colour::Black);
  EXPECT_EQ(m.colour({2, 1}), Colour::White);
  const Vec2 c = m.centre({3, 1});
  EXPECT_NEAR(c.x(), -0.15, 1e-12);
  EXPECT_NEAR(c.y(), 1.15, 1e-12);
  const auto cell = m.cell_of({-0.5, 1.0});
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(*cell, (CellIndex{0, 0}));
}

TEST(GridMap, CentreIsExactForTheUsualCells) {
  const GridMap m({0.0, 0.0, 15.0, 15.0}, {}, 0.8);
  EXPECT_EQ(m.centre({20, 20}), Vec2(2.05, 2.05));
  EXPECT_EQ(m.centre({0, 149}), Vec2(0.05, 14.95));
}

TEST(GridMap, CellOfBoundaries) {
  const GridMap m = small_map();
  EXPECT_EQ(*m.cell_of({0.0, 0.0}), (CellIndex{0, 0}));
  EXPECT_EQ(*m.cell_of({0.05, 0.95}), (CellIndex{0, 9}));
  // A cell boundary belongs to the cell above it, even where x * 10 rounds below the integer.
  EXPECT_EQ(*m.cell_of({0.3, 0.7}), (CellIndex{3, 7}));
  EXPECT_EQ(*m.cell_of({0.1 + 0.2, 0.6}), (CellIndex{3, 6}));
  EXPECT_EQ(*m.cell_of({0.1 + 0.7, 0.6}), (CellIndex{8, 6}));  // 0.7999999999999999
  EXPECT_EQ(*m.cell_of({0.29999, 0.0}), (CellIndex{2, 0}));
  // The far edges are closed and belong to the last cell.
  EXPECT_EQ(*m.cell_of({1.0, 1.0}), (CellIndex{9, 9}));
  EXPECT_EQ(*m.cell_of({1.0, 0.5}), (CellIndex{9, 5}));
}

TEST(GridMap, CellOfOutsideIsNullopt) {
  const GridMap m = small_map();
  EXPECT_FALSE(m.cell_of({-1e-6, 0.5}).has_value());
  EXPECT_FALSE(m.cell_of({0.5, 1.0 + 1e-6}).has_value());
  EXPECT_FALSE(m.cell_of({1.5, 1.5}).has_value());
  EXPECT_FALSE(m.cell_of({std::nan(""), 0.5}).has_value());
}

TEST(GridMap, IsBlocked) {
  const GridMap m = small_map();
  EXPECT_TRUE(m.is_blocked({0.5, 0.5}));
  EXPECT_TRUE(m.is_blocked({0.41, 0.59}));
  // The obstacle's boundary is not blocked.
  EXPECT_FALSE(m.is_blocked({0.4, 0.5}));
  EXPECT_FALSE(m.is_blocked({0.6, 0.6}));
  EXPECT_FALSE(m.is_blocked({0.5, 0.39}));
  // Grey cells are not blocked; only black ones and outside the arena.
  EXPECT_FALSE(m.is_blocked({0.05, 0.05}));
  EXPECT_FALSE(m.is_blocked({1.0, 1.0}));
  EXPECT_TRUE(m.is_blocked({1.01, 0.5}));
  EXPECT_TRUE(m.is_blocked({0.5, -0.01}));
}

TEST(GridMap, Clearance) {
  const GridMap m({0.0, 0.0, 2.0, 2.0}, {{0.4, 0.4, 0.2, 0.2}, {1.5, 0.0, 0.5, 0.1}}, 0.1);
  EXPECT_NEAR(m.clearance({0.5, 0.1}), 0.3, 1e-12);     // below the first obstacle
  EXPECT_NEAR(m.clearance({0.9, 1.0}), 0.5, 1e-12);     // 0.3, 0.4 off its corner
  EXPECT_NEAR(m.clearance({1.7, 0.3}), 0.2, 1e-12);     // above the second one
  EXPECT_DOUBLE_EQ(m.clearance({0.5, 0.5}), 0.0);       // inside
  EXPECT_DOUBLE_EQ(m.clearance({0.6, 0.45}), 0.0);      // on the boundary
  const GridMap empty({0.0, 0.0, 1.0, 1.0}, {}, 0.1);
  EXPECT_TRUE(std::isinf(empty.clearance({0.5, 0.5})));
}

TEST(GridMap, OpenFieldMarginsAreExact) {
  // eps 0.8 round [3, 4, 2, 4]: grown to x in [2.2, 5.8], y in [3.2, 8.8].
  const GridMap m({0.0, 0.0, 15.0, 15.0},
                  {{3, 4, 2, 4}, {7, 1, 1.5, 5}, {6, 9, 4, 1.5}, {11, 5, 1.5, 3.5}}, 0.8);
  EXPECT_EQ(m.colour({21, 50}), Colour::White);  // x [2.1, 2.2]
  EXPECT_EQ(m.colour({22, 50}), Colour::Grey);   // x [2.2, 2.3]
  EXPECT_EQ(m.colour({30, 50}), Colour::Black);
  EXPECT_EQ(m.colour({57, 50}), Colour::Grey);   // x [5.7, 5.8]
  EXPECT_EQ(m.colour({58, 50}), Colour::White);  // x [5.8, 5.9]
  EXPECT_EQ(m.colour({40, 31}), Colour::White);  // y [3.1, 3.2]
  EXPECT_EQ(m.colour({40, 32}), Colour::Grey);
  EXPECT_EQ(m.colour({7, 100}), Colour::Grey);   // x [0.7, 0.8]: arena margin
  EXPECT_EQ(m.colour({8, 100}), Colour::White);
  EXPECT_EQ(m.colour({141, 100}), Colour::White);  // x [14.1, 14.2]
  EXPECT_EQ(m.colour({142, 100}), Colour::Grey);   // x [14.2, 14.3]
}

}  // namespace
}  // namespace herd
