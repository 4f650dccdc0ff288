// Unit tests of the sheepdog's phase machine (MODEL.md section 7): positioning, pushing, waypoint
// advance, goal, restore, and the stall report of section 10.
#include "herd/sheepdog_controller.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace herd {
namespace {

using test_support::expect_vec;

// Open 20 x 20 arena, no obstacles.
GridMap open_map() { return GridMap({0.0, 0.0, 20.0, 20.0}, {}, 1.0); }

// Waypoints (5,10), (10,10), (15,10) on the line y = 10; goal (15.5, 10) in the last one's
// neighbourhood but distinct from it, so p_d() at the last waypoint can be told apart. R_F 1, k 1,
// default tolerances (tol_position 0.1, tol_waypoint 0.2, eta_bar 1.5), stall after 5 s.
SheepdogConfig line_config() {
  SheepdogConfig c;
  c.waypoints = {{5.0, 10.0}, {10.0, 10.0}, {15.0, 10.0}};
  c.goal = {15.5, 10.0};
  c.R_F = 1.0;
  c.speed = 1.0;
  return c;
}

TEST(SheepdogController, StartsPositioningAtTheSecondWaypoint) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);
  EXPECT_EQ(dog.phase(), Phase::Positioning);
  EXPECT_EQ(dog.waypoint(), 1u);
  expect_vec(dog.p_d(), 10.0, 10.0);

  // c_F (5,10), p_d (10,10): pbar = (5,10) + 2 (-1, 0) = (3, 10). Dog (0,10): mu = (1,0), distance
  // to c_F 5 >= 2R so lambda 0: v = (1, 0). Not within 0.1 of pbar: no switch, no event.
  const SheepdogStep s = dog.step({0.0, 10.0}, {5.0, 10.0}, 0.0);
  EXPECT_EQ(s.phase, Phase::Positioning);
  EXPECT_EQ(s.waypoint, 1u);
  expect_vec(s.v, 1.0, 0.0);
  EXPECT_TRUE(s.events.empty());
}

TEST(SheepdogController, SwitchesToPushingNearPbar) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);
  // pbar (3, 10). Dog 0.15 from it: still positioning.
  SheepdogStep s = dog.step({3.15, 10.0}, {5.0, 10.0}, 0.0);
  EXPECT_EQ(s.phase, Phase::Positioning);
  EXPECT_TRUE(s.events.empty());

  // Dog (2.95, 10): 0.05 < 0.1 from pbar -> pushing, with an event. Pushing law:
  // mu' = -unit(10 - 2.95, 0) = (-1,0); xi = 1.5 (1,0); distance to c_F 2.05 >= 2, lambda 0.
  // Sum (0.5, 0) -> v = (1, 0).
  s = dog.step({2.95, 10.0}, {5.0, 10.0}, 0.01);
  EXPECT_EQ(s.phase, Phase::Pushing);
  EXPECT_EQ(dog.phase(), Phase::Pushing);
  EXPECT_EQ(s.waypoint, 1u);
  EXPECT_FALSE(s.events.empty());
  expect_vec(s.v, 1.0, 0.0);

  // Still pushing next step, dog now inside 2R: (3.05, 10) -> distance 1.95 < 2, lambda (-1, 0).
  // mu' (-1,0) + xi (1.5,0) + lambda (-1,0) = (-0.5, 0) -> v = (-1, 0). No new event.
  s = dog.step({3.05, 10.0}, {5.0, 10.0}, 0.02);
  EXPECT_EQ(s.phase, Phase::Pushing);
  EXPECT_TRUE(s.events.empty());
  expect_vec(s.v, -1.0, 0.0);
}

TEST(SheepdogController, WaypointReachedGoesBackToPositioningForTheNextOne) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);
  dog.step({2.95, 10.0}, {5.0, 10.0}, 0.0);
  ASSERT_EQ(dog.phase(), Phase::Pushing);

  // c_F (9.7, 10): 0.3 from p_d (10,10), not < 0.2: keep pushing waypoint 1.
  SheepdogStep s = dog.step({7.5, 10.0}, {9.7, 10.0}, 1.0);
  EXPECT_EQ(s.phase, Phase::Pushing);
  EXPECT_EQ(s.waypoint, 1u);

  // c_F (9.9, 10): 0.1 < 0.2 -> waypoint 2 (the last), positioning, p_d = goal (15.5, 10).
  // pbar = (9.9, 10) + 2 (-1, 0) = (7.9, 10); dog (7.5, 10) is 0.4 from it: still positioning.
  // mu = (1, 0); distance to c_F 2.4 >= 2, lambda 0 -> v = (1, 0).
  s = dog.step({7.5, 10.0}, {9.9, 10.0}, 1.01);
  EXPECT_EQ(s.phase, Phase::Positioning);
  EXPECT_EQ(s.waypoint, 2u);
  EXPECT_EQ(dog.waypoint(), 2u);
  EXPECT_FALSE(s.events.empty());
  expect_vec(s.v, 1.0, 0.0);
  expect_vec(dog.p_d(), 15.5, 10.0);
}

TEST(SheepdogController, PdIsTheGoalAtTheLastWaypointAndReachingItIsDone) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);
  dog.restore(Phase::Pushing, 2);
  EXPECT_EQ(dog.waypoint(), 2u);
  expect_vec(dog.p_d(), 15.5, 10.0);  // the goal, not the waypoint centre (15, 10)

  // c_F on the last waypoint (15, 10) is 0.5 from the goal: not done, still pushing.
  SheepdogStep s = dog.step({12.5, 10.0}, {15.0, 10.0}, 0.0);
  EXPECT_EQ(s.phase, Phase::Pushing);

  // c_F (15.4, 10): 0.1 < 0.2 from the goal -> Done, zero velocity, an event.
  s = dog.step({12.9, 10.0}, {15.4, 10.0}, 0.01);
  EXPECT_EQ(s.phase, Phase::Done);
  EXPECT_EQ(dog.phase(), Phase::Done);
  EXPECT_FALSE(s.events.empty());
  expect_vec(s.v, 0.0, 0.0, 0.0);

  // Done stays done, whatever the positions.
  s = dog.step({0.0, 0.0}, {5.0, 5.0}, 0.02);
  EXPECT_EQ(s.phase, Phase::Done);
  expect_vec(s.v, 0.0, 0.0, 0.0);
}

TEST(SheepdogController, RestoreResumesAndClampsTheWaypoint) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);

  dog.restore(Phase::Pushing, 1);
  EXPECT_EQ(dog.phase(), Phase::Pushing);
  EXPECT_EQ(dog.waypoint(), 1u);
  // Pushing towards (10,10) with c_F (5,10), dog (2.5,10): mu' (-1,0) + xi (1.5,0), lambda 0 -> (1,0).
  SheepdogStep s = dog.step({2.5, 10.0}, {5.0, 10.0}, 0.0);
  EXPECT_EQ(s.phase, Phase::Pushing);
  expect_vec(s.v, 1.0, 0.0);

  dog.restore(Phase::Positioning, 0);  // waypoint 0 is the start: clamped to 1
  EXPECT_EQ(dog.phase(), Phase::Positioning);
  EXPECT_EQ(dog.waypoint(), 1u);

  dog.restore(Phase::Pushing, 99);  // past the end: clamped to the last index, 2
  EXPECT_EQ(dog.waypoint(), 2u);
  expect_vec(dog.p_d(), 15.5, 10.0);

  dog.restore(Phase::Positioning, 2);
  EXPECT_EQ(dog.waypoint(), 2u);
  EXPECT_EQ(dog.phase(), Phase::Positioning);
}

TEST(SheepdogController, PbarOutsideTheArenaTooLongStalls) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);
  // c_F (0.5, 10), p_d (10, 10): pbar = (0.5 - 2, 10) = (-1.5, 10), outside the arena.
  const Vec2 c_F(0.5, 10.0), p_s(5.0, 5.0);
  for (double t : {0.0, 1.0, 2.5, 4.9}) {
    const SheepdogStep s = dog.step(p_s, c_F, t);
    EXPECT_EQ(s.phase, Phase::Positioning) << "t = " << t;
    EXPECT_GT(s.v.norm(), 0.5) << "t = " << t;  // still trying: positioning law, speed k = 1
  }
  const SheepdogStep s = dog.step(p_s, c_F, 5.1);  // 5.1 s >= stall_after_s since t = 0
  EXPECT_EQ(s.phase, Phase::Stalled);
  EXPECT_EQ(dog.phase(), Phase::Stalled);
  EXPECT_FALSE(s.events.empty());
  expect_vec(s.v, 0.0, 0.0, 0.0);

  // Stalled stays stalled, even with a reachable pbar now.
  const SheepdogStep later = dog.step(p_s, {5.0, 10.0}, 6.0);
  EXPECT_EQ(later.phase, Phase::Stalled);
  expect_vec(later.v, 0.0, 0.0, 0.0);
}

TEST(SheepdogController, ShortExcursionsOfPbarDoNotStall) {
  const GridMap map = open_map();
  SheepdogController dog(line_config(), map);
  const Vec2 outside(0.5, 10.0);  // pbar (-1.5, 10): blocked
  const Vec2 inside(5.0, 10.0);   // pbar (3, 10): free
  const Vec2 p_s(15.0, 15.0);     // far from every pbar, so no switch to pushing
  for (double t : {0.0, 2.0, 4.0}) EXPECT_EQ(dog.step(p_s, outside, t).phase, Phase::Positioning);
  EXPECT_EQ(dog.step(p_s, inside, 4.5).phase, Phase::Positioning);  // resets the clock
  // Blocked again from t = 5: 9.5 - 5 = 4.5 s < 5 s, although 9.5 s since the first excursion.
  for (double t : {5.0, 7.0, 9.5}) EXPECT_EQ(dog.step(p_s, outside, t).phase, Phase::Positioning) << t;
  // 10.5 - 5 = 5.5 s >= 5 s: now it stalls.
  EXPECT_EQ(dog.step(p_s, outside, 10.5).phase, Phase::Stalled);
}

TEST(SheepdogController, PbarInsideAnObstacleAlsoStalls) {
  // Obstacle [1, 9, 1, 2]: pbar (1.5, 10) for c_F (3.5, 10) and p_d (10, 10) lies in its interior.
  const GridMap map({0.0, 0.0, 20.0, 20.0}, {{1.0, 9.0, 1.0, 2.0}}, 1.0);
  SheepdogConfig c = line_config();
  c.stall_after_s = 2.0;
  SheepdogController dog(c, map);
  EXPECT_EQ(dog.step({15.0, 15.0}, {3.5, 10.0}, 0.0).phase, Phase::Positioning);
  EXPECT_EQ(dog.step({15.0, 15.0}, {3.5, 10.0}, 1.5).phase, Phase::Positioning);
  const SheepdogStep s = dog.step({15.0, 15.0}, {3.5, 10.0}, 2.5);
  EXPECT_EQ(s.phase, Phase::Stalled);
  expect_vec(s.v, 0.0, 0.0, 0.0);
}

TEST(SheepdogController, RefusesFewerThanTwoWaypoints) {
  const GridMap map = open_map();
  SheepdogConfig c = line_config();
  c.waypoints = {{5.0, 10.0}};
  EXPECT_THROW(SheepdogController(c, map), std::invalid_argument);
  c.waypoints.clear();
  EXPECT_THROW(SheepdogController(c, map), std::invalid_argument);
  c.waypoints = {{5.0, 10.0}, {10.0, 10.0}};
  EXPECT_NO_THROW(SheepdogController(c, map));
}

TEST(SheepdogController, TwoWaypointsPushStraightToTheGoal) {
  // With waypoints {start, end} the first p_d is already the last: the goal.
  const GridMap map = open_map();
  SheepdogConfig c = line_config();
  c.waypoints = {{5.0, 10.0}, {15.0, 10.0}};
  SheepdogController dog(c, map);
  EXPECT_EQ(dog.waypoint(), 1u);
  expect_vec(dog.p_d(), 15.5, 10.0);
}

}  // namespace
}  // namespace herd
