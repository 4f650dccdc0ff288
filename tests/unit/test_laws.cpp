// Unit tests of the control laws (MODEL.md sections 7 and 8). Every expected value is worked out
// by hand in the comment next to it; none is recomputed with the code under test.
#include "herd/laws.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace herd {
namespace {

using test_support::expect_vec;
using test_support::kTol;

void expect_finite(const Vec2& v) {
  EXPECT_TRUE(std::isfinite(v.x()) && std::isfinite(v.y())) << "(" << v.x() << ", " << v.y() << ")";
}

// ---- beta ----

TEST(Beta, ZeroInsideTheDeadBand) {
  EXPECT_EQ(beta(0.0, 0.01), 0.0);    // |e| = 0 <= eps_d
  EXPECT_EQ(beta(0.005, 0.01), 0.0);  // 0.005 <= 0.01
  EXPECT_EQ(beta(0.01, 0.01), 0.0);   // |e| = eps_d is still in the band (<=)
}

TEST(Beta, LinearRampBetweenEpsAndTwoEps) {
  EXPECT_NEAR(beta(0.015, 0.01), 0.5, kTol);   // (0.015 - 0.01) / 0.01 = 0.5
  EXPECT_NEAR(beta(0.0125, 0.01), 0.25, kTol); // (0.0125 - 0.01) / 0.01 = 0.25
  EXPECT_NEAR(beta(0.019, 0.01), 0.9, kTol);   // (0.019 - 0.01) / 0.01 = 0.9
  EXPECT_NEAR(beta(0.3, 0.2), 0.5, kTol);      // other eps_d: (0.3 - 0.2) / 0.2 = 0.5
}

TEST(Beta, OneFromTwoEpsOn) {
  EXPECT_EQ(beta(0.02, 0.01), 1.0);  // |e| = 2 eps_d: saturated
  EXPECT_EQ(beta(0.5, 0.01), 1.0);
  EXPECT_EQ(beta(1e6, 0.01), 1.0);
}

TEST(Beta, SymmetricInE) {
  EXPECT_EQ(beta(-0.01, 0.01), 0.0);
  EXPECT_NEAR(beta(-0.015, 0.01), 0.5, kTol);
  EXPECT_EQ(beta(-0.02, 0.01), 1.0);
  EXPECT_EQ(beta(-3.0, 0.01), 1.0);
}

// ---- psi and the leader ----

TEST(Psi, PointsFromTheSheepdogToTheCentroidScaledByEta) {
  // c_F - p_s = (3, 4), |.| = 5, unit (0.6, 0.8); eta 1 -> (0.6, 0.8), eta 0.5 -> (0.3, 0.4).
  expect_vec(psi({3.0, 4.0}, {0.0, 0.0}, 1.0), 0.6, 0.8);
  expect_vec(psi({3.0, 4.0}, {0.0, 0.0}, 0.5), 0.3, 0.4);
  // Dog right of c_F: push is to the left. c_F - p_s = (-2, 0) -> (-1, 0).
  expect_vec(psi({1.0, 1.0}, {3.0, 1.0}, 1.0), -1.0, 0.0);
  // eta = 0: no push at all.
  expect_vec(psi({3.0, 4.0}, {0.0, 0.0}, 0.0), 0.0, 0.0);
}

TEST(Psi, ZeroWhenTheSheepdogStandsOnTheCentroid) {
  const Vec2 v = psi({2.0, 2.0}, {2.0, 2.0}, 1.0);
  expect_finite(v);
  expect_vec(v, 0.0, 0.0, 0.0);
}

TEST(LeaderVelocity, IsVmaxTimesPsi) {
  expect_vec(leader_velocity({0.3, 0.4}, 2.0), 0.6, 0.8);  // 2 * (0.3, 0.4)
  expect_vec(leader_velocity({0.0, -1.0}, 0.5), 0.0, -0.5);
  expect_vec(leader_velocity({0.0, 0.0}, 1.0), 0.0, 0.0);
}

// ---- 1-DOF agents ----

TEST(OneDofVelocity, TooFarMovesTowardsTarget) {
  // p_i (0,0), p_j (3,0), d 2: e = 1 >= 2 eps_d so beta = 1, dbar = +(1,0); s = (1,0), v = 0.8 (1,0).
  expect_vec(one_dof_velocity({0.0, 0.0}, {3.0, 0.0}, 2.0, {0.0, 0.0}, 0.01, 0.8), 0.8, 0.0);
  // Vertical: p_j (1, 5), p_i (1, 1), d 1: e = 3, dbar (0,1) -> (0, 1).
  expect_vec(one_dof_velocity({1.0, 1.0}, {1.0, 5.0}, 1.0, {0.0, 0.0}, 0.01, 1.0), 0.0, 1.0);
}

TEST(OneDofVelocity, TooCloseMovesAwayFromTarget) {
  // p_j (1,0), d 2: e = -1, beta 1, dbar = -(1,0); v = (-1, 0).
  expect_vec(one_dof_velocity({0.0, 0.0}, {1.0, 0.0}, 2.0, {0.0, 0.0}, 0.01, 1.0), -1.0, 0.0);
}

TEST(OneDofVelocity, RampScalesSpeedBelowSaturation) {
  // p_j (2.015, 0), d 2: e = 0.015, beta = 0.5, s = (0.5, 0); ||s|| < 1 so v = 1 * 0.5 * (1,0).
  expect_vec(one_dof_velocity({0.0, 0.0}, {2.015, 0.0}, 2.0, {0.0, 0.0}, 0.01, 1.0), 0.5, 0.0, 1e-9);
  // Too close by 0.015: (-0.5, 0).
  expect_vec(one_dof_velocity({0.0, 0.0}, {1.985, 0.0}, 2.0, {0.0, 0.0}, 0.01, 1.0), -0.5, 0.0, 1e-9);
}

TEST(OneDofVelocity, DeadBandWithPsiIsPurePsi) {
  // e = 0.005 <= eps_d: beta 0, s = psi = (0, 0.5), ||s|| = 0.5; v = 2 * 0.5 * (0,1) = (0, 1).
  expect_vec(one_dof_velocity({0.0, 0.0}, {2.005, 0.0}, 2.0, {0.0, 0.5}, 0.01, 2.0), 0.0, 1.0);
  // psi of unit length, v_max 0.7: (0.7 * 0.6, 0.7 * 0.8) = (0.42, 0.56).
  expect_vec(one_dof_velocity({0.0, 0.0}, {2.0, 0.0}, 2.0, {0.6, 0.8}, 0.01, 0.7), 0.42, 0.56);
}

TEST(OneDofVelocity, ZeroInTheDeadBandWithoutPsi) {
  expect_vec(one_dof_velocity({0.0, 0.0}, {2.005, 0.0}, 2.0, {0.0, 0.0}, 0.01, 1.0), 0.0, 0.0, 0.0);
  expect_vec(one_dof_velocity({0.0, 0.0}, {2.0, 0.0}, 2.0, {0.0, 0.0}, 0.01, 1.0), 0.0, 0.0, 0.0);  // e = 0
}

TEST(OneDofVelocity, SpeedSaturatesAtVmax) {
  // Too far (beta 1, dbar (1,0)) plus psi (0,1): s = (1,1), ||s|| = sqrt 2 > 1, so
  // v = v_max * (1,1)/sqrt 2; v_max 1 -> (0.70710678, 0.70710678), speed exactly 1.
  const Vec2 v = one_dof_velocity({0.0, 0.0}, {5.0, 0.0}, 1.0, {0.0, 1.0}, 0.01, 1.0);
  expect_vec(v, 0.7071067811865476, 0.7071067811865476);
  EXPECT_NEAR(v.norm(), 1.0, kTol);
  // v_max 0.5: half of that.
  expect_vec(one_dof_velocity({0.0, 0.0}, {5.0, 0.0}, 1.0, {0.0, 1.0}, 0.01, 0.5), 0.3535533905932738,
             0.3535533905932738);
}

TEST(OneDofVelocity, PsiCancellingTheCorrectionGivesZeroNotNaN) {
  // Too far: beta dbar = (1,0); psi (-1,0): s = 0 -> v = 0.
  const Vec2 v = one_dof_velocity({0.0, 0.0}, {5.0, 0.0}, 1.0, {-1.0, 0.0}, 0.01, 1.0);
  expect_finite(v);
  expect_vec(v, 0.0, 0.0);
}

TEST(OneDofVelocity, CoincidentWithTargetGivesPsiOnly) {
  // p_i == p_j, d 1: e = -1 but the direction to j is undefined: dbar = 0, s = psi = (0, 0.5).
  const Vec2 v = one_dof_velocity({1.0, 1.0}, {1.0, 1.0}, 1.0, {0.0, 0.5}, 0.01, 1.0);
  expect_finite(v);
  expect_vec(v, 0.0, 0.5);
  expect_vec(one_dof_velocity({1.0, 1.0}, {1.0, 1.0}, 1.0, {0.0, 0.0}, 0.01, 1.0), 0.0, 0.0, 0.0);
}

// ---- ordinary followers ----

TEST(FollowerTarget, PicksTheIntersectionOnTheGivenSide) {
  // p_j (0,0), p_l (2,0), both radii sqrt 2: chord at x = (4 + 2 - 2) / 4 = 1, half-height
  // sqrt(2 - 1) = 1. Left of j -> l (+y) is (1, 1), right is (1, -1).
  const double r = std::sqrt(2.0);
  expect_vec(follower_target({0.0, 0.0}, r, {2.0, 0.0}, r, +1), 1.0, 1.0);
  expect_vec(follower_target({0.0, 0.0}, r, {2.0, 0.0}, r, -1), 1.0, -1.0);
  // Swapping j and l flips "left": j (2,0) -> l (0,0) points along -x, its left is -y.
  expect_vec(follower_target({2.0, 0.0}, r, {0.0, 0.0}, r, +1), 1.0, -1.0);
}

TEST(FollowerTarget, SideIsRelativeToTheDirectedLine) {
  // j (1,1) -> l (1,3) points along +y; its left is -x. Radii sqrt 2: chord at y = 2, half-width 1:
  // left (0, 2), right (2, 2).
  const double r = std::sqrt(2.0);
  expect_vec(follower_target({1.0, 1.0}, r, {1.0, 3.0}, r, +1), 0.0, 2.0);
  expect_vec(follower_target({1.0, 1.0}, r, {1.0, 3.0}, r, -1), 2.0, 2.0);
}

TEST(FollowerTarget, UnequalRadii) {
  // j (0,0) r 5, l (8,0) r 5: chord at x = (64 + 25 - 25)/16 = 4, h = sqrt(25 - 16) = 3 -> (4, +-3).
  expect_vec(follower_target({0.0, 0.0}, 5.0, {8.0, 0.0}, 5.0, +1), 4.0, 3.0);
  // j (0,0) r 3, l (5,0) r 4: along = (25 + 9 - 16)/10 = 1.8, h = sqrt(9 - 3.24) = 2.4 -> (1.8, -2.4).
  expect_vec(follower_target({0.0, 0.0}, 3.0, {5.0, 0.0}, 4.0, -1), 1.8, -2.4);
}

TEST(FollowerTarget, CirclesTooFarApartGiveTheFractionPoint) {
  // j (0,0) r 1, l (10,0) r 3: 10 > 1 + 3, no intersection. Fraction 1/(1+3) = 0.25 -> (2.5, 0),
  // on both sides.
  expect_vec(follower_target({0.0, 0.0}, 1.0, {10.0, 0.0}, 3.0, +1), 2.5, 0.0);
  expect_vec(follower_target({0.0, 0.0}, 1.0, {10.0, 0.0}, 3.0, -1), 2.5, 0.0);
  // j (2,2) r 1, l (2,6) r 1: distance 4 > 2; fraction 0.5 -> (2, 4).
  expect_vec(follower_target({2.0, 2.0}, 1.0, {2.0, 6.0}, 1.0, +1), 2.0, 4.0);
}

TEST(FollowerTarget, OneCircleInsideTheOtherGivesTheFractionPoint) {
  // j (0,0) r 5, l (1,0) r 1: distance 1 < 5 - 1, no intersection. Fraction 5/6 -> (5/6, 0).
  expect_vec(follower_target({0.0, 0.0}, 5.0, {1.0, 0.0}, 1.0, +1), 5.0 / 6.0, 0.0);
}

TEST(FollowerTarget, DegenerateInputsStayFinite) {
  // Concentric targets: no intersection; fraction 1/(1+1) of a zero segment -> p_j.
  const Vec2 a = follower_target({1.0, 1.0}, 1.0, {1.0, 1.0}, 1.0, +1);
  expect_finite(a);
  expect_vec(a, 1.0, 1.0);
  // Both radii zero: circles do not meet; total 0 -> midpoint (1, 0).
  const Vec2 b = follower_target({0.0, 0.0}, 0.0, {2.0, 0.0}, 0.0, +1);
  expect_finite(b);
  expect_vec(b, 1.0, 0.0);
}

TEST(FollowerVelocity, SlowsDownInsideEpsF) {
  // Target 0.02 m away, eps_f 0.05: factor 0.02/0.05 = 0.4 -> (0.4, 0) at v_max 1.
  expect_vec(follower_velocity({0.0, 0.0}, {0.02, 0.0}, 0.05, 1.0), 0.4, 0.0);
  // Target 0.03 m along -y, v_max 2: 2 * 0.6 * (0,-1) = (0, -1.2).
  expect_vec(follower_velocity({1.0, 1.0}, {1.0, 0.97}, 0.05, 2.0), 0.0, -1.2);
}

TEST(FollowerVelocity, FullSpeedOutsideEpsF) {
  // Target (3,4) away: factor min(1, 5/0.05) = 1, unit (0.6, 0.8); v_max 0.5 -> (0.3, 0.4).
  expect_vec(follower_velocity({0.0, 0.0}, {3.0, 4.0}, 0.05, 0.5), 0.3, 0.4);
  // Exactly eps_f away along x: factor 1 -> (1, 0).
  expect_vec(follower_velocity({0.0, 0.0}, {0.05, 0.0}, 0.05, 1.0), 1.0, 0.0);
}

TEST(FollowerVelocity, ZeroAtTheTarget) {
  const Vec2 v = follower_velocity({2.0, 3.0}, {2.0, 3.0}, 0.05, 1.0);
  expect_finite(v);
  expect_vec(v, 0.0, 0.0, 0.0);
}

// ---- sheepdog ----

TEST(DogLambda, InsideTwoRPointsAwayFromTheCentroid) {
  // c_F (0,0), R 1, p_s (1.5, 0): 1.5 < 2; lambda = -unit(c_F - p_s) = -unit(-1.5, 0) = (1, 0).
  expect_vec(dog_lambda({1.5, 0.0}, {0.0, 0.0}, 1.0), 1.0, 0.0);
  // p_s (0, -1.999): lambda = -unit(0, 1.999) = (0, -1).
  expect_vec(dog_lambda({0.0, -1.999}, {0.0, 0.0}, 1.0), 0.0, -1.0);
  // p_s (0.3, 0.4), c_F (0,0): 0.5 < 2; -unit(-0.3, -0.4) = (0.6, 0.8).
  expect_vec(dog_lambda({0.3, 0.4}, {0.0, 0.0}, 1.0), 0.6, 0.8);
}

TEST(DogLambda, ZeroAtAndBeyondTwoR) {
  expect_vec(dog_lambda({2.0, 0.0}, {0.0, 0.0}, 1.0), 0.0, 0.0, 0.0);  // exactly 2R: outside
  expect_vec(dog_lambda({3.0, 4.0}, {0.0, 0.0}, 1.0), 0.0, 0.0, 0.0);  // 5 > 2
  expect_vec(dog_lambda({0.0, 3.0}, {0.0, 1.0}, 1.0), 0.0, 0.0, 0.0);  // distance 2 = 2R
}

TEST(DogLambda, OnTheCentroidIsZeroNotNaN) {
  const Vec2 v = dog_lambda({1.0, 1.0}, {1.0, 1.0}, 1.0);
  expect_finite(v);
  expect_vec(v, 0.0, 0.0, 0.0);
}

TEST(Pbar, StandsTwoRBehindTheCentroid) {
  // c_F (0,0), p_d (5,0), R 1: unit(c_F - p_d) = (-1, 0), pbar = (-2, 0).
  expect_vec(pbar({0.0, 0.0}, {5.0, 0.0}, 1.0), -2.0, 0.0);
  // c_F (1,1), p_d (4,5), R 0.5: unit(-3,-4) = (-0.6,-0.8), pbar = (1,1) + 1 * (-0.6,-0.8) = (0.4, 0.2).
  expect_vec(pbar({1.0, 1.0}, {4.0, 5.0}, 0.5), 0.4, 0.2);
  // p_d == c_F: no direction, pbar = c_F.
  const Vec2 p = pbar({1.0, 1.0}, {1.0, 1.0}, 0.5);
  expect_finite(p);
  expect_vec(p, 1.0, 1.0);
}

TEST(PositioningVelocity, HeadsForPbarWhenFarFromTheFormation) {
  // c_F (0,0), p_d (5,0), R 1: pbar (-2,0). Dog (-4,0): mu = unit(2,0) = (1,0); distance 4 >= 2,
  // lambda 0; v = k (1,0).
  expect_vec(positioning_velocity({-4.0, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.0), 1.0, 0.0);
  expect_vec(positioning_velocity({-4.0, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 0.7), 0.7, 0.0);
  // Dog (-2, 3): mu = unit(0, -3) = (0, -1); distance sqrt 13 > 2; v = (0, -k).
  expect_vec(positioning_velocity({-2.0, 3.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.0), 0.0, -1.0);
}

TEST(PositioningVelocity, LambdaDeflectsInsideTwoR) {
  // Dog (0,-1), pbar (-2,0): mu = unit(-2, 1) = (-0.894427, 0.447214); distance 1 < 2,
  // lambda = -unit(0, 1) = (0, -1). Sum (-0.894427, -0.552786), norm sqrt(0.8 + 0.305573) = 1.051462;
  // unit: (-0.850651, -0.525731).
  expect_vec(positioning_velocity({0.0, -1.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.0), -0.850651, -0.525731,
             1e-6);
}

TEST(PositioningVelocity, ZeroVectorsGiveNoNaN) {
  // Dog on pbar (-2,0): mu = 0; distance to c_F is exactly 2R, lambda 0 -> v = 0.
  const Vec2 a = positioning_velocity({-2.0, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.0);
  expect_finite(a);
  expect_vec(a, 0.0, 0.0);
  // Dog on c_F: mu = unit(-2, 0) = (-1,0); lambda = -unit(0) = 0 -> v = (-1, 0).
  const Vec2 b = positioning_velocity({0.0, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.0);
  expect_finite(b);
  expect_vec(b, -1.0, 0.0);
  // Everything on one point: all terms zero.
  const Vec2 c = positioning_velocity({1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}, 1.0, 1.0);
  expect_finite(c);
  expect_vec(c, 0.0, 0.0);
}

TEST(PushingVelocity, InsideTwoRBacksOff) {
  // c_F (0,0), p_d (5,0), R 1, eta_bar 1.5, dog (-1.5, 0):
  // mu' = -unit(6.5, 0) = (-1,0); xi = 1.5 unit(1.5, 0) = (1.5, 0); distance 1.5 < 2,
  // lambda = -unit(1.5, 0) = (-1, 0). Sum (-0.5, 0) -> v = (-k, 0).
  expect_vec(pushing_velocity({-1.5, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.5, 1.0), -1.0, 0.0);
  expect_vec(pushing_velocity({-1.5, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.5, 0.4), -0.4, 0.0);
}

TEST(PushingVelocity, OutsideTwoRClosesIn) {
  // Dog (-2.5, 0): mu' = (-1,0), xi = (1.5, 0), lambda 0 (2.5 >= 2). Sum (0.5, 0) -> (k, 0).
  expect_vec(pushing_velocity({-2.5, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.5, 1.0), 1.0, 0.0);
}

TEST(PushingVelocity, OffAxisConfiguration) {
  // c_F (0,0), p_d (0,5), R 1, eta_bar 1.5, dog (3, 0):
  // mu' = -unit(-3, 5) = (3, -5)/sqrt 34 = (0.514496, -0.857493); xi = 1.5 unit(-3, 0) = (-1.5, 0);
  // lambda 0 (3 >= 2). Sum (-0.985504, -0.857493), norm sqrt(0.971219 + 0.735294) = 1.306336;
  // unit (-0.754404, -0.656411).
  expect_vec(pushing_velocity({3.0, 0.0}, {0.0, 0.0}, {0.0, 5.0}, 1.0, 1.5, 1.0), -0.754404, -0.656411,
             1e-6);
}

TEST(PushingVelocity, ZeroVectorsGiveNoNaN) {
  // eta_bar 1 (outside the model's range, but a pure function must stay finite), dog (-2.5, 0):
  // mu' = (-1,0), xi = (1,0), lambda 0: the sum is zero -> v = 0.
  const Vec2 a = pushing_velocity({-2.5, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.0, 1.0);
  expect_finite(a);
  expect_vec(a, 0.0, 0.0);
  // Dog on c_F: xi = 0, lambda = 0, mu' = -unit(5, 0) -> v = (-1, 0).
  const Vec2 b = pushing_velocity({0.0, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.5, 1.0);
  expect_finite(b);
  expect_vec(b, -1.0, 0.0);
  // Dog on p_d (5,0), c_F (0,0): mu' = 0, xi = 1.5 (-1, 0), lambda 0 -> v = (-1, 0).
  const Vec2 c = pushing_velocity({5.0, 0.0}, {0.0, 0.0}, {5.0, 0.0}, 1.0, 1.5, 1.0);
  expect_finite(c);
  expect_vec(c, -1.0, 0.0);
}

// ---- clamp ----

TEST(ClampSpeed, ScalesDownFastCommands) {
  expect_vec(clamp_speed({3.0, 4.0}, 1.0), 0.6, 0.8);   // |.| = 5 -> scaled by 1/5
  expect_vec(clamp_speed({0.0, -2.0}, 0.5), 0.0, -0.5);
}

TEST(ClampSpeed, LeavesSlowCommandsUnchanged) {
  const Vec2 v = clamp_speed({0.3, 0.4}, 1.0);
  EXPECT_EQ(v.x(), 0.3);
  EXPECT_EQ(v.y(), 0.4);
  expect_vec(clamp_speed({3.0, 4.0}, 5.0), 3.0, 4.0);  // exactly at v_max
  expect_vec(clamp_speed({0.0, 0.0}, 1.0), 0.0, 0.0, 0.0);
}

}  // namespace
}  // namespace herd
