// Unit tests of the `routed` sheepdog's geometry (pushing points at walls and in corners, the dog's
// own route around obstacles and the formation) and of the strategy registry.
#include "herd/local_run.hpp"
#include "herd/routed_strategy.hpp"
#include "herd/scenario.hpp"
#include "herd/strategy_registry.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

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

// A push chosen for c_F with the dog at p_s, the goal at `goal`: the reach computed as the strategy does.
struct Pick {
  FormationField field;
  DogReach outside, around;
  std::optional<PushChoice> choice;
  Pick(const GridMap& map, const Vec2& goal, const Vec2& c_F, const Vec2& p_s, double R_F = 0.8)
      : field(map, goal, R_F),
        outside(map, field.cell_free(), p_s, c_F, 2.0 * R_F + 0.05, kP.clearance),
        around(map, field.cell_free(), p_s, c_F, R_F + kP.gap, kP.clearance) {
    choice = choose_push_point({map, field, c_F, p_s, R_F, &outside, &around, nullptr}, kP);
  }
};

TEST(RoutedGeometry, InTheOpenThePushIsStraightAtTheGoalFromBehind) {
  const GridMap map = open_map();
  const Pick pick(map, {18.0, 10.0}, {10.0, 10.0}, {4.0, 12.0});
  ASSERT_TRUE(pick.choice);
  test_support::expect_vec(pick.choice->direction, 1.0, 0.0, 1e-9);
  test_support::expect_vec(pick.choice->point, 10.0 - kP.push_factor * 0.8, 10.0, 1e-9);
  EXPECT_TRUE(pick.choice->radial);
  test_support::expect_vec(pick.choice->staging, 10.0 - 1.6 - kP.stage_margin, 10.0, 1e-9);
}

TEST(RoutedGeometry, TheFieldLeadsAroundAnObstacleAndOutOfAWall) {
  const GridMap map({0.0, 0.0, 20.0, 20.0}, {{9.0, 0.0, 1.0, 15.0}}, 0.8);
  const FormationField field(map, {15.0, 5.0}, 0.8);
  EXPECT_GT(field.potential({5.0, 5.0}), 2.0 * std::hypot(4.0, 10.0));  // up, round the wall's end and down
  EXPECT_TRUE(field.fits({5.0, 5.0}));
  EXPECT_FALSE(field.fits({5.0, 0.5}));  // the disc overlaps the arena's edge
  // Pressed into the edge: the potential is above any distance and falls as the disc gets clear.
  EXPECT_GT(field.potential({5.0, 0.5}), field.potential({5.0, 5.0}));
  EXPECT_GT(field.potential({5.0, 0.5}), field.potential({5.0, 0.7}));
  EXPECT_FALSE(std::isfinite(field.potential({9.5, 5.0})));
}

TEST(RoutedGeometry, AlongAWallThePushIsRadialFromBehindAlongIt) {
  // c_F 0.9 m above the bottom wall, the goal far along it: the dog comes in behind, at the same height.
  const GridMap map = open_map();
  const Pick pick(map, {18.0, 1.0}, {5.0, 0.9}, {2.0, 6.0});
  ASSERT_TRUE(pick.choice);
  EXPECT_TRUE(pick.choice->radial);
  EXPECT_GT(pick.choice->direction.x(), 0.9);
  EXPECT_GE(pick.choice->direction.y(), 0.0);  // along the wall, or away from it: never into it
  EXPECT_GE(free_distance(map, pick.choice->staging), kP.clearance);
}

TEST(RoutedGeometry, AgainstAWallWithTheGoalAwayFromItThePushTurnsUntilTheDogFits) {
  // Straight behind is outside the arena: the push turns until its staging point is inside, and c_F
  // still gains height.
  const GridMap map = open_map();
  const Pick pick(map, {10.0, 18.0}, {10.0, 0.9}, {3.0, 5.0});
  ASSERT_TRUE(pick.choice);
  EXPECT_TRUE(pick.choice->radial);
  EXPECT_GT(pick.choice->direction.y(), 0.0);
  EXPECT_GE(free_distance(map, pick.choice->point), kP.clearance);
  EXPECT_GE(free_distance(map, pick.choice->staging), kP.clearance);
  EXPECT_LT((pick.choice->point - Vec2(10.0, 0.9)).norm(), 2.0 * 0.8);  // within the sensing radius
}

TEST(RoutedGeometry, InACornerThePushIsFromThePocketOutOfIt) {
  // No staging point behind c_F lies in the arena for a push that gains: the dog pushes from the
  // pocket between the formation and the corner, out of the corner.
  const GridMap map = open_map();
  const Vec2 c_F(1.2, 1.2);
  const Pick pick(map, {18.0, 18.0}, c_F, {6.0, 6.0});
  ASSERT_TRUE(pick.choice);
  EXPECT_FALSE(pick.choice->radial);
  EXPECT_GE(free_distance(map, pick.choice->point), kP.clearance);
  EXPECT_GT(pick.choice->direction.x(), 0.0);
  EXPECT_GT(pick.choice->direction.y(), 0.0);
  EXPECT_LT((pick.choice->point - c_F).norm(), 2.0 * 0.8);
}

TEST(RoutedGeometry, NoPushWhenTheDogCannotGetBehindTheFormation) {
  // A dead-end corridor just wide enough for the formation, c_F near its closed end, the goal out
  // of its open end: the only pushes that gain start in the pocket behind c_F, which the dog cannot
  // reach past the formation.
  const GridMap map({0.0, 0.0, 14.0, 8.0}, {{0.0, 0.0, 8.0, 2.1}, {0.0, 3.9, 8.0, 4.1}}, 0.8);
  const Pick pick(map, {11.0, 5.0}, {1.1, 3.0}, {6.0, 3.0});
  EXPECT_FALSE(pick.choice);
  // With the dog already in the pocket the same push exists.
  const Pick inside(map, {11.0, 5.0}, {1.1, 3.0}, {0.15, 3.0});
  EXPECT_TRUE(inside.choice);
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

// On its way to a radial staging point the dog keeps outside the sensing disc the whole way, as the
// reach that found the point did: no 5 cm cut into the disc (it would count as inside there).
TEST(RoutedGeometry, ARouteOutsideAGivenDiscStaysOutOfIt) {
  const GridMap map = open_map();
  const Vec2 c_F(10.0, 10.0);
  const double solid = 2.0 * 0.8 + 0.05;
  const Vec2 from = c_F + Vec2(0.0, solid + 0.01), to = c_F + Vec2(0.0, -(solid + 0.1));
  const auto r = dog_route(map, from, to, c_F, 0.8, kP, solid);
  ASSERT_FALSE(r.empty());
  for (const Vec2& q : r) EXPECT_GE((q - c_F).norm(), solid) << q.transpose();
  EXPECT_DOUBLE_EQ(route_keep_out(solid + 0.01, solid, 0.8, kP), solid);
  EXPECT_DOUBLE_EQ(route_keep_out(solid - 0.02, solid, 0.8, kP), solid - 0.07);  // inside: it may leave
  EXPECT_DOUBLE_EQ(route_keep_out(3.0, 0.0, 0.8, kP), 0.8 + kP.gap);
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

// The whole strategy, in process: a dead end that herd check accepts ends early as blocked, and a
// formation in a corner is brought out of it and along the wall to the goal.
LocalRunResult run_routed(const std::string& resource) {
  ScenarioDef def = load_scenario_file(std::string(HERD_TEST_RESOURCES) + "/strategies/" + resource);
  def.dog_strategy = "routed";
  return run_local(build_scenario(def));
}

TEST(RoutedStrategy, ADeadEndTheDogCannotGetBehindEndsEarlyAsBlocked) {
  const LocalRunResult r = run_routed("dead_end.yaml");
  EXPECT_EQ(r.end, RunEnd::Blocked);
  EXPECT_TRUE(r.stalled);
  EXPECT_LT(r.sim_time_s, 10.0);  // stall_after_s, not max_time (120 s)
}

TEST(RoutedStrategy, BringsAFormationOutOfACornerToTheGoal) {
  const LocalRunResult r = run_routed("corner_wall.yaml");
  EXPECT_TRUE(r.reached_goal);
}

// The only way behind the formation is round it and up a band one cell wide between the wall and
// the sensing disc: the dog goes there for its radial push instead of hovering on the disc's rim.
TEST(RoutedStrategy, GoesDownTheNarrowBandBesideAWallToPush) {
  const LocalRunResult r = run_routed("blocked_line.yaml");
  EXPECT_TRUE(r.reached_goal);
  EXPECT_LT(r.sim_time_s, 60.0);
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
