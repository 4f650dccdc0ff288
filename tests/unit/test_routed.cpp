// Unit tests of the `routed` sheepdog's geometry (pushing points at walls and in corners, the dog's
// own route around obstacles and the formation) and of the strategy registry.
#include "herd/local_run.hpp"
#include "herd/routed_strategy.hpp"
#include "herd/scenario.hpp"
#include "herd/strategy_registry.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace herd {
namespace {

const RoutedParams kP;

// 20 x 20 arena, eps 0.8, no obstacles.
GridMap open_map() { return GridMap({0.0, 0.0, 20.0, 20.0}, {}, 0.8); }

TEST(RoutedGeometry, FreeDistanceCountsTheArenaEdgesAndObstacles) {
  const GridMap map({0.0, 0.0, 10.0, 10.0}, {{4.0, 4.0, 1.0, 1.0}}, 0.5);
  EXPECT_NEAR(free_distance(map, {1.0, 5.0}), 1.0, 1e-12);
  EXPECT_NEAR(free_distance(map, {3.5, 4.5}), 0.5, 1e-12);
  EXPECT_LE(free_distance(map, {4.5, 4.5}), 0.0);
  EXPECT_LE(free_distance(map, {-1.0, 4.5}), 0.0);
}

TEST(RoutedGeometry, InTheOpenThePushingPointIsStraightBehind) {
  const GridMap map = open_map();
  const auto c = choose_push_point(map, {10.0, 10.0}, {1.0, 0.0}, 0.8, kP);
  ASSERT_TRUE(c);
  test_support::expect_vec(c->point, 10.0 - kP.push_factor * 0.8, 10.0, 1e-9);
  EXPECT_EQ(c->turn_deg, 0.0);
}

TEST(RoutedGeometry, AgainstAWallThePushingPointSlidesTheFormationAlongIt) {
  // c_F 0.9 m above the bottom wall, the path straight up and away: straight behind is outside the
  // arena, so the push turns until the dog stands inside it, and c_F still gains height.
  const GridMap map = open_map();
  const auto c = choose_push_point(map, {10.0, 0.9}, {0.0, 1.0}, 0.8, kP);
  ASSERT_TRUE(c);
  EXPECT_GE(free_distance(map, c->point), kP.clearance);
  EXPECT_GT(std::abs(c->turn_deg), 0.0);
  EXPECT_LE(std::abs(c->turn_deg), kP.max_turn_deg);
  EXPECT_GT(c->direction.y(), 0.0);
  EXPECT_GE((c->point - Vec2(10.0, 0.9)).norm(), 0.8 + kP.gap - 1e-9);
  EXPECT_LT((c->point - Vec2(10.0, 0.9)).norm(), 2.0 * 0.8);  // within the sheep's sensing radius
}

TEST(RoutedGeometry, InACornerThePushingPointIsInsideTheArenaAndMovesTheFormationOut) {
  const GridMap map = open_map();
  const Vec2 c_F(1.1, 1.1);
  const auto c = choose_push_point(map, c_F, unit(Vec2(1.0, 1.0)), 0.8, kP);
  ASSERT_TRUE(c);
  EXPECT_GE(free_distance(map, c->point), kP.clearance);
  EXPECT_GT(c->direction.x() + c->direction.y(), 0.0);
  EXPECT_LT((c->point - c_F).norm(), 2.0 * 0.8);
}

TEST(RoutedGeometry, NoPushingPointWhenEveryDirectionRunsIntoAWall) {
  // Wanted direction straight into the wall the formation already touches: nothing within 80 degrees moves it.
  const GridMap map = open_map();
  EXPECT_FALSE(choose_push_point(map, {10.0, 0.85}, {0.0, -1.0}, 0.8, kP));
}

double route_length(const std::vector<Vec2>& r, const Vec2& from) {
  double d = 0.0;
  Vec2 last = from;
  for (const Vec2& q : r) {
    d += (q - last).norm();
    last = q;
  }
  return d;
}

TEST(RoutedGeometry, TheDogRoutesAroundAnObstacle) {
  const GridMap map({0.0, 0.0, 20.0, 20.0}, {{9.0, 5.0, 1.0, 10.0}}, 0.8);
  const Vec2 from(5.0, 10.0), to(15.0, 10.0), far_c_F(18.0, 18.0);
  const auto r = dog_route(map, from, to, far_c_F, 0.8, kP);
  ASSERT_FALSE(r.empty());
  test_support::expect_vec(r.back(), 15.0, 10.0);
  for (const Vec2& q : r) EXPECT_GE(free_distance(map, q), kP.clearance) << q.transpose();
  EXPECT_GT(route_length(r, from), 10.0 + 1.0);  // not through the wall
}

TEST(RoutedGeometry, TheDogRoutesAroundTheFormation) {
  const GridMap map = open_map();
  const Vec2 from(6.0, 10.0), to(14.0, 10.0), c_F(10.0, 10.0);
  const auto r = dog_route(map, from, to, c_F, 0.8, kP);
  ASSERT_FALSE(r.empty());
  for (const Vec2& q : r) EXPECT_GE((q - c_F).norm(), 2.0 * 0.8) << q.transpose();
}

TEST(RoutedGeometry, NoRouteIntoAWalledOffPocket) {
  const GridMap map({0.0, 0.0, 20.0, 20.0}, {{4.0, 4.0, 4.0, 0.5}, {4.0, 7.5, 4.0, 0.5}, {4.0, 4.0, 0.5, 4.0},
                                             {7.5, 4.0, 0.5, 4.0}}, 0.8);
  EXPECT_TRUE(dog_route(map, {15.0, 15.0}, {6.0, 6.0}, {1.0, 19.0}, 0.8, kP).empty());
}

TEST(RoutedGeometry, SafeVelocityNeverDrivesIntoAWall) {
  const GridMap map = open_map();
  const Vec2 v = safe_velocity(map, {10.0, 0.04}, {0.0, -1.0}, 0.05);
  EXPECT_GE(free_distance(map, Vec2(10.0, 0.04) + 0.01 * v), 0.04 - 1e-12);
}

TEST(StrategyRegistry, KnowsPaperAndRoutedAndRefusesOthersNamingThem) {
  const auto names = sheepdog_strategy_names();
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0], "paper");
  EXPECT_EQ(names[1], "routed");
  SheepdogConfig c;
  c.waypoints = {{5.0, 10.0}, {15.0, 10.0}};
  c.goal = {15.0, 10.0};
  c.R_F = 0.8;
  const GridMap map = open_map();
  EXPECT_NE(dynamic_cast<SheepdogController*>(make_sheepdog_strategy("paper", c, map).get()), nullptr);
  EXPECT_NE(dynamic_cast<RoutedStrategy*>(make_sheepdog_strategy("routed", c, map).get()), nullptr);
  try {
    make_sheepdog_strategy("nope", c, map);
    FAIL() << "no throw";
  } catch (const UnknownStrategy& e) {
    EXPECT_NE(std::string(e.what()).find("paper, routed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sheep_law_names().front(), "paper");
}

TEST(StrategyRegistry, TheScenarioNamesTheStrategyAndAnUnknownOneIsRefused) {
  const std::string base =
      "name: t\narena: {origin: [0, 0], size: [20, 20]}\nformation:\n  sheep:\n    - {id: 1, position: [9, 10]}\n"
      "    - {id: 2, position: [11, 10]}\n    - {id: 3, position: [10, 11.5]}\n"
      "  edges: [[2, 1], [3, 1], [3, 2]]\nsheepdog:\n  position: [5, 10]\n";
  EXPECT_EQ(parse_scenario(base + "goal: [15, 10]\n", "t.yaml").dog_strategy, "paper");
  EXPECT_EQ(parse_scenario(base + "  strategy: routed\ngoal: [15, 10]\n", "t.yaml").dog_strategy, "routed");
  try {
    parse_scenario(base + "  strategy: fancy\ngoal: [15, 10]\n", "t.yaml");
    FAIL() << "no throw";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "sheepdog.strategy");
    EXPECT_NE(e.problem().find("known: paper, routed"), std::string::npos) << e.what();
  }
  const std::string text = with_dog_strategy(base + "goal: [15, 10]\n", "t.yaml", "routed");
  EXPECT_EQ(parse_scenario(text, "t.yaml").dog_strategy, "routed");
}

}  // namespace
}  // namespace herd
