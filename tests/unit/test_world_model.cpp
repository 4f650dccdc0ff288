// Unit tests of the world (MODEL.md sections 1 and 3), the run metrics (section 9) and the
// in-process reference run.
#include "herd/local_run.hpp"
#include "herd/metrics.hpp"
#include "herd/scenario.hpp"
#include "herd/world_model.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace herd {
namespace {

using test_support::expect_vec;
using test_support::kTol;

std::string scenario_path(const std::string& name) {
  return std::string(HERD_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

// open_field: sheep 1 (1.5,2.5), 2 (2.5,2.5), 3 (2.5,1.5), 4 (1.5,1.5) -- a unit square, so
// R_F = sqrt(2)/2 and 2 R_F = sqrt 2; c_F (2,2). Edges 1->2, 2->3, 3->1 (coleaders), 4->1, 4->3
// (sheep 4 an ordinary follower). Sheepdog (0.5,0.5), speed 1; dt 0.01; all v_max 1.
const Scenario& open_field() {
  static const Scenario s = load_scenario(scenario_path("open_field"));
  return s;
}

// A 10 x 10 arena with one obstacle [5, 0, 1, 1] in its lower edge, and the sheepdog parked in
// the corner between them at (4.995, 0.005): one step of 1 m/s along +x enters the obstacle, one
// along -y leaves the arena.
const Scenario& small_world() {
  static const Scenario s = build_scenario(parse_scenario(R"(
name: t
arena: {origin: [0.0, 0.0], size: [10.0, 10.0]}
obstacles:
  - [5.0, 0.0, 1.0, 1.0]
formation:
  sheep:
    - {id: 1, position: [1.5, 6.5]}
    - {id: 2, position: [2.5, 6.5]}
    - {id: 3, position: [2.5, 5.5]}
    - {id: 4, position: [1.5, 5.5]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]
sheepdog: {position: [4.995, 0.005], speed: 1.0}
goal: [8.0, 8.0]
map: {margin: 0.8}
simulation: {dt: 0.01, max_time: 10}
)", "t.yaml"));
  return s;
}

void step_n(WorldModel& w, int n, RunMetrics* m = nullptr) {
  for (int k = 0; k < n; ++k) {
    const StepOutcome out = w.step();
    if (m) {
      m->add_contacts(out.contacts);
      m->record(w);
    }
  }
}

// ---- WorldModel ----

TEST(WorldModel, StartsAtTheScenarioPositions) {
  WorldModel w(open_field());
  EXPECT_EQ(w.sheep_count(), 4);
  EXPECT_EQ(w.tick(), 0u);
  EXPECT_EQ(w.t(), 0.0);
  expect_vec(w.position(1), 1.5, 2.5);
  expect_vec(w.position(2), 2.5, 2.5);
  expect_vec(w.position(3), 2.5, 1.5);
  expect_vec(w.position(4), 1.5, 1.5);
  expect_vec(w.position(kSheepdogId), 0.5, 0.5);
  expect_vec(w.c_F(), 2.0, 2.0);
  for (int id = 0; id <= 4; ++id) expect_vec(w.command(id), 0.0, 0.0, 0.0);
}

TEST(WorldModel, SetCommandRejectsNonFiniteAndKeepsThePreviousVelocity) {
  WorldModel w(open_field());
  ASSERT_TRUE(w.set_command(1, {0.3, 0.4}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(w.set_command(1, {nan, 0.0}));
  EXPECT_FALSE(w.set_command(1, {0.0, nan}));
  EXPECT_FALSE(w.set_command(1, {inf, 0.0}));
  EXPECT_FALSE(w.set_command(1, {0.0, -inf}));
  EXPECT_FALSE(w.set_command(kSheepdogId, {nan, nan}));
  EXPECT_EQ(w.command(1).x(), 0.3);
  EXPECT_EQ(w.command(1).y(), 0.4);
  expect_vec(w.command(kSheepdogId), 0.0, 0.0, 0.0);
  // The rejected command leaves no trace in the step either: sheep 1 moves by 0.01 (0.3, 0.4).
  w.step();
  expect_vec(w.position(1), 1.503, 2.504);
}

TEST(WorldModel, SetCommandClampsToVmax) {
  WorldModel w(open_field());
  EXPECT_TRUE(w.set_command(2, {3.0, 4.0}));  // speed 5 > 1 -> (0.6, 0.8)
  expect_vec(w.command(2), 0.6, 0.8);
  EXPECT_TRUE(w.set_command(kSheepdogId, {0.0, -2.0}));  // dog speed 1 -> (0, -1)
  expect_vec(w.command(kSheepdogId), 0.0, -1.0);
  EXPECT_TRUE(w.set_command(3, {0.5, 0.0}));  // below v_max: unchanged
  expect_vec(w.command(3), 0.5, 0.0);
}

TEST(WorldModel, EulerStepMovesEveryAgentByDtTimesV) {
  WorldModel w(open_field());
  // dt 0.01: each agent moves by 0.01 v.
  w.set_command(kSheepdogId, {0.5, 0.0});
  w.set_command(1, {0.2, -0.1});
  w.set_command(2, {0.0, 1.0});
  w.set_command(3, {-0.6, 0.8});
  w.set_command(4, {-1.0, 0.0});
  w.step();
  EXPECT_EQ(w.tick(), 1u);
  EXPECT_NEAR(w.t(), 0.01, kTol);
  expect_vec(w.position(kSheepdogId), 0.505, 0.5);
  expect_vec(w.position(1), 1.502, 2.499);
  expect_vec(w.position(2), 2.5, 2.51);
  expect_vec(w.position(3), 2.494, 1.508);
  expect_vec(w.position(4), 1.49, 1.5);
  // c_F is the mean: (2,2) + 0.01 * mean of the sheep velocities (-1.4/4, 1.7/4) = (1.9965, 2.00425).
  expect_vec(w.c_F(), 1.9965, 2.00425);
  // Commands persist: a second step moves again by the same amounts.
  w.step();
  expect_vec(w.position(kSheepdogId), 0.51, 0.5);
  expect_vec(w.position(4), 1.48, 1.5);
  EXPECT_EQ(w.tick(), 2u);
}

TEST(WorldModel, StepsAreComputedFromTheSameState) {
  // Sheep 4 told to go where sheep 1 is, sheep 1 told to go away: in one step each moves from its
  // own old position only -- sheep 4 does not see sheep 1's new position.
  WorldModel w(open_field());
  w.set_command(1, {1.0, 0.0});
  w.set_command(4, {0.0, 1.0});
  w.step();
  expect_vec(w.position(1), 1.51, 2.5);
  expect_vec(w.position(4), 1.5, 1.51);
  // Observation after the step reports the new positions of the targets.
  const SheepObservation o = w.observe_sheep(4);
  ASSERT_EQ(o.targets.size(), 2u);
  expect_vec(o.targets[0].second, 1.51, 2.5);
}

TEST(WorldModel, StepIntoAnObstacleOrOutOfTheArenaIsRefusedAndReported) {
  const Scenario& s = small_world();
  WorldModel w(s);
  expect_vec(w.position(kSheepdogId), 4.995, 0.005);
  w.set_command(1, {1.0, 0.0});  // a free sheep in the open still moves

  // +x: candidate (5.005, 0.005) lies inside obstacle [5,6] x [0,1] -> refused, contact for 0.
  w.set_command(kSheepdogId, {1.0, 0.0});
  StepOutcome out = w.step();
  ASSERT_EQ(out.contacts.size(), 1u);
  EXPECT_EQ(out.contacts[0], kSheepdogId);
  expect_vec(w.position(kSheepdogId), 4.995, 0.005);
  expect_vec(w.position(1), 1.51, 6.5);

  // -y: candidate (4.995, -0.005) is outside the arena -> refused, contact again.
  w.set_command(kSheepdogId, {0.0, -1.0});
  out = w.step();
  ASSERT_EQ(out.contacts.size(), 1u);
  EXPECT_EQ(out.contacts[0], kSheepdogId);
  expect_vec(w.position(kSheepdogId), 4.995, 0.005);
  expect_vec(w.position(1), 1.52, 6.5);

  // +y along the obstacle's face (x = 4.995 < 5): free.
  w.set_command(kSheepdogId, {0.0, 1.0});
  out = w.step();
  EXPECT_TRUE(out.contacts.empty());
  expect_vec(w.position(kSheepdogId), 4.995, 0.015);
}

TEST(WorldModel, SheepAtTheArenaEdgeAreStoppedToo) {
  WorldModel w(small_world());
  // Sheep 1 at (1.5, 6.5), 1 m/s along -x: it reaches x = 0.0 after 150 steps, the 151st would
  // leave the arena. Everyone else stands still.
  w.set_command(1, {-1.0, 0.0});
  int contacts = 0;
  for (int k = 0; k < 160; ++k)
    for (int id : w.step().contacts) {
      EXPECT_EQ(id, 1);
      ++contacts;
    }
  EXPECT_GE(contacts, 9);
  EXPECT_LE(contacts, 11);
  EXPECT_GE(w.position(1).x(), 0.0);
  EXPECT_LT(w.position(1).x(), 0.01 + kTol);
}

TEST(WorldModel, OrdinaryFollowerNeverSeesTheSheepdog) {
  WorldModel w(open_field());
  // Park the dog right on c_F (2,2): from (0.5,0.5) along (1,1)/sqrt 2 at 1 m/s, 1.5 sqrt 2 =
  // 2.1213 m, i.e. ~212 steps.
  w.set_command(kSheepdogId, Vec2(1.0, 1.0).normalized());
  for (int k = 0; k < 212; ++k) {
    w.step();
    const SheepObservation o = w.observe_sheep(4);
    EXPECT_FALSE(o.sheepdog.has_value()) << "step " << k;
    EXPECT_FALSE(o.c_F.has_value()) << "step " << k;
  }
  EXPECT_LT((w.position(kSheepdogId) - Vec2(2.0, 2.0)).norm(), 0.02);
}

TEST(WorldModel, ColeadersSeeTheSheepdogOnlyInsideTwoRF) {
  WorldModel w(open_field());
  // Dog from (0.5,0.5) towards c_F (2,2) at 1 m/s: its distance to c_F after n steps is
  // 2.12132 - 0.01 n. 2 R_F = 1.41421: after 70 steps 1.42132 (outside), after 71 steps 1.41132.
  w.set_command(kSheepdogId, Vec2(1.0, 1.0).normalized());
  step_n(w, 70);
  for (int id : {1, 2, 3, 4}) {
    const SheepObservation o = w.observe_sheep(id);
    EXPECT_FALSE(o.sheepdog.has_value()) << "sheep " << id;
    EXPECT_FALSE(o.c_F.has_value()) << "sheep " << id;
  }
  step_n(w, 1);
  for (int id : {1, 2, 3}) {
    const SheepObservation o = w.observe_sheep(id);
    ASSERT_TRUE(o.sheepdog.has_value()) << "sheep " << id;
    ASSERT_TRUE(o.c_F.has_value()) << "sheep " << id;
    // 71 steps of 0.01 m along the diagonal: (0.5 + 0.71/sqrt 2) on both axes = 1.002046.
    expect_vec(*o.sheepdog, 1.0020458, 1.0020458, 1e-6);
    expect_vec(*o.c_F, 2.0, 2.0);
  }
  EXPECT_FALSE(w.observe_sheep(4).sheepdog.has_value());

  // And back out: reverse; after 1 step the distance is 1.42132 again -> hidden.
  w.set_command(kSheepdogId, Vec2(-1.0, -1.0).normalized());
  step_n(w, 1);
  for (int id : {1, 2, 3, 4}) EXPECT_FALSE(w.observe_sheep(id).sheepdog.has_value()) << "sheep " << id;
}

TEST(WorldModel, TargetsAreExactlyTheOutNeighbours) {
  WorldModel w(open_field());
  struct Expect {
    int id;
    std::vector<int> targets;
  };
  for (const Expect& e : {Expect{1, {2}}, Expect{2, {3}}, Expect{3, {1}}, Expect{4, {1, 3}}}) {
    const SheepObservation o = w.observe_sheep(e.id);
    expect_vec(o.self, w.position(e.id).x(), w.position(e.id).y(), 0.0);
    ASSERT_EQ(o.targets.size(), e.targets.size()) << "sheep " << e.id;
    for (std::size_t k = 0; k < e.targets.size(); ++k) {
      EXPECT_EQ(o.targets[k].first, e.targets[k]) << "sheep " << e.id;
      const Vec2& p = o.targets[k].second;
      EXPECT_EQ(p, w.position(e.targets[k])) << "sheep " << e.id;
    }
  }
  // Sheep 1 follows 2 at (2.5, 2.5); sheep 4 follows 1 at (1.5, 2.5) and 3 at (2.5, 1.5).
  expect_vec(w.observe_sheep(1).targets[0].second, 2.5, 2.5);
  expect_vec(w.observe_sheep(4).targets[0].second, 1.5, 2.5);
  expect_vec(w.observe_sheep(4).targets[1].second, 2.5, 1.5);
}

// ---- RunMetrics ----

TEST(RunMetrics, ZeroDistortionAtTheStart) {
  WorldModel w(open_field());
  RunMetrics m(w);
  EXPECT_EQ(m.max_distortion(), 0.0);
  EXPECT_EQ(m.distortion_now(), 0.0);
  EXPECT_EQ(m.mean_distortion(), 0.0);
  EXPECT_EQ(m.contacts(), 0u);
  EXPECT_NEAR(m.min_sheep_distance_m(), 1.0, kTol);  // unit square: side 1
  // Nearest to an obstacle: sheep 2 (2.5, 2.5) to [3,5] x [4,8]: dx 0.5, dy 1.5 -> sqrt 2.5.
  EXPECT_NEAR(m.min_clearance_m(), std::sqrt(2.5), kTol);
  EXPECT_EQ(m.cf_travel_m(), 0.0);
  EXPECT_EQ(m.dog_travel_m(), 0.0);
}

TEST(RunMetrics, DistortionTravelAndSheepDistanceAfterAKnownMove) {
  WorldModel w(open_field());
  RunMetrics m(w);
  // Sheep 2 moves at (-1, 0) for 10 steps: (2.5,2.5) -> (2.4,2.5). The dog moves (1,0) for 10
  // steps: 0.1 m. After n steps: edge 1->2 (d 1) has length 1 - 0.01 n, distortion 0.01 n; edge
  // 2->3 (d 1): sqrt((0.01 n)^2 + 1) - 1 <= 0.005 (smaller). So at n = 10 the worst is 0.1, and the
  // mean over the 11 samples (n = 0..10) is 0.01 (0 + 1 + ... + 10) / 11 = 0.55 / 11 = 0.05.
  w.set_command(2, {-1.0, 0.0});
  w.set_command(kSheepdogId, {1.0, 0.0});
  step_n(w, 10, &m);
  expect_vec(w.position(2), 2.4, 2.5);
  EXPECT_NEAR(m.distortion_now(), 0.1, 1e-9);
  EXPECT_NEAR(m.max_distortion(), 0.1, 1e-9);
  EXPECT_NEAR(m.mean_distortion(), 0.05, 1e-9);
  // Sheep 1 and 2 are now 0.9 apart, the closest pair.
  EXPECT_NEAR(m.min_sheep_distance_m(), 0.9, 1e-9);
  // c_F moved by (-0.1/4, 0): 0.025 m. The dog 0.1 m.
  EXPECT_NEAR(m.cf_travel_m(), 0.025, 1e-9);
  EXPECT_NEAR(m.dog_travel_m(), 0.1, 1e-9);
  // The minimum clearance is a minimum over time: still sqrt 2.5 from the start.
  EXPECT_NEAR(m.min_clearance_m(), std::sqrt(2.5), kTol);

  // Moving sheep 2 back to (2.5, 2.5) brings the distortion now to 0 but not the max.
  w.set_command(2, {1.0, 0.0});
  w.set_command(kSheepdogId, {0.0, 0.0});
  step_n(w, 10, &m);
  EXPECT_NEAR(m.distortion_now(), 0.0, 1e-9);
  EXPECT_NEAR(m.max_distortion(), 0.1, 1e-9);
  // Samples n = 0..20: 0.01 * (55 + 9 + 8 + ... + 0) = 0.01 * (55 + 45) = 1.0 over 21 samples.
  EXPECT_NEAR(m.mean_distortion(), 1.0 / 21.0, 1e-9);
  EXPECT_NEAR(m.cf_travel_m(), 0.05, 1e-9);  // 0.025 out, 0.025 back
  EXPECT_NEAR(m.dog_travel_m(), 0.1, 1e-9);
}

TEST(RunMetrics, DistortionIsRelativeToTheDesiredDistance) {
  // A square of side 2 (sheep 1 (2,6), 2 (4,6), 3 (4,4), 4 (2,4); R_F = sqrt 2, margin 1.5): sheep 2
  // moves (-1, 0) for 10 steps to (3.9, 6). Edge 1->2 (d 2) is now 1.9: |1.9 - 2| / 2 = 0.05; edge
  // 2->3 (d 2) is sqrt(0.01 + 4) = 2.0025: 0.00125. So the worst relative distortion is 0.05 (an
  // absolute one would be 0.1). Sheep 1 and 2 are 1.9 apart, the closest pair.
  const Scenario s = build_scenario(parse_scenario(R"(
name: square2
arena: {origin: [0.0, 0.0], size: [10.0, 10.0]}
formation:
  sheep:
    - {id: 1, position: [2.0, 6.0]}
    - {id: 2, position: [4.0, 6.0]}
    - {id: 3, position: [4.0, 4.0]}
    - {id: 4, position: [2.0, 4.0]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]
sheepdog: {position: [0.5, 0.5]}
goal: [8.0, 8.0]
map: {margin: 1.5}
)", "square2.yaml"));
  WorldModel w(s);
  RunMetrics m(w);
  EXPECT_EQ(m.max_distortion(), 0.0);
  EXPECT_NEAR(m.min_sheep_distance_m(), 2.0, kTol);
  w.set_command(2, {-1.0, 0.0});
  step_n(w, 10, &m);
  EXPECT_NEAR(m.distortion_now(), 0.05, 1e-9);
  EXPECT_NEAR(m.max_distortion(), 0.05, 1e-9);
  EXPECT_NEAR(m.min_sheep_distance_m(), 1.9, 1e-9);
}

TEST(RunMetrics, MinSheepDistanceCoversEveryPair) {
  // open_field: sheep 4 (1.5,1.5) moves (0, 1) for 20 steps to (1.5, 1.7), 0.8 from sheep 1 (1.5, 2.5).
  // Edge 4->1 (d 1): 0.2; edge 4->3: sqrt(1 + 0.04) - 1 = 0.0198. Worst 0.2.
  WorldModel w(open_field());
  RunMetrics m(w);
  w.set_command(4, {0.0, 1.0});
  step_n(w, 20, &m);
  EXPECT_NEAR(m.min_sheep_distance_m(), 0.8, 1e-9);
  EXPECT_NEAR(m.max_distortion(), 0.2, 1e-9);
}

TEST(RunMetrics, CountsContactsPerAgent) {
  WorldModel w(open_field());
  RunMetrics m(w);
  m.add_contacts({0, 2, 0});
  m.add_contacts({});
  m.add_contacts({4});
  EXPECT_EQ(m.contacts(), 4u);
  const auto& per = m.contacts_per_agent();
  ASSERT_EQ(per.size(), 5u);  // every agent 0..4 listed, with 0 when it never touched
  EXPECT_EQ(per.at(0), 2u);
  EXPECT_EQ(per.at(1), 0u);
  EXPECT_EQ(per.at(2), 1u);
  EXPECT_EQ(per.at(3), 0u);
  EXPECT_EQ(per.at(4), 1u);
}

TEST(RunMetrics, ContactsFromRefusedStepsAreCounted) {
  WorldModel w(small_world());
  RunMetrics m(w);
  w.set_command(kSheepdogId, {1.0, 0.0});  // into the obstacle every tick
  step_n(w, 3, &m);
  EXPECT_EQ(m.contacts(), 3u);
  EXPECT_EQ(m.contacts_per_agent().at(kSheepdogId), 3u);
  EXPECT_EQ(m.dog_travel_m(), 0.0);
  // The dog stands 0.005 m from the obstacle's face x = 5.
  EXPECT_NEAR(m.min_clearance_m(), 0.005, 1e-9);
}

// ---- percentile ----

TEST(Percentile, SmallVectors) {
  EXPECT_EQ(percentile({}, 50.0), 0.0);
  EXPECT_EQ(percentile({7.0}, 0.0), 7.0);
  EXPECT_EQ(percentile({7.0}, 50.0), 7.0);
  EXPECT_EQ(percentile({7.0}, 100.0), 7.0);
  // Unsorted input {3, 1, 2}: sorted 1, 2, 3; p0 1, p50 rank 1 -> 2, p100 3.
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 0.0), 1.0);
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 50.0), 2.0);
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 100.0), 3.0);
  // {4, 1, 3, 2}: sorted 1..4; p50 rank 1.5 -> 2.5; p25 rank 0.75 -> 1.75; p90 rank 2.7 -> 3.7.
  EXPECT_NEAR(percentile({4.0, 1.0, 3.0, 2.0}, 50.0), 2.5, kTol);
  EXPECT_NEAR(percentile({4.0, 1.0, 3.0, 2.0}, 25.0), 1.75, kTol);
  EXPECT_NEAR(percentile({4.0, 1.0, 3.0, 2.0}, 90.0), 3.7, kTol);
  // {10, 20}: p50 15.
  EXPECT_NEAR(percentile({10.0, 20.0}, 50.0), 15.0, kTol);
  // p outside [0, 100] is clamped.
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, -5.0), 1.0);
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 150.0), 3.0);
}

// ---- the in-process reference run ----

struct RunRecord {
  LocalRunResult result;
  std::vector<std::uint64_t> hashes;  // one per tick: FNV-1a of the bits of every position
  Vec2 final_cf{0.0, 0.0};
  double max_distortion = 0.0;
  std::uint64_t contacts = 0;
};

std::uint64_t hash_positions(const WorldModel& w) {
  std::uint64_t h = 1469598103934665603ull;
  for (int id = 0; id <= w.sheep_count(); ++id)
    for (double c : {w.position(id).x(), w.position(id).y()}) {
      std::uint64_t bits;
      std::memcpy(&bits, &c, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xffu;
        h *= 1099511628211ull;
      }
    }
  return h;
}

RunRecord record_run(const Scenario& s) {
  RunRecord r;
  LocalRunHooks hooks;
  hooks.observer = [&r](const WorldModel& w, const SheepdogStep&, const RunMetrics&) {
    r.hashes.push_back(hash_positions(w));
    r.final_cf = w.c_F();
  };
  r.result = run_local(s, hooks);
  r.max_distortion = r.result.metrics->max_distortion();
  r.contacts = r.result.metrics->contacts();
  return r;
}

void expect_reaches_goal(const std::string& name) {
  const Scenario s = load_scenario(scenario_path(name));
  const RunRecord r = record_run(s);
  EXPECT_TRUE(r.result.reached_goal) << name;
  EXPECT_FALSE(r.result.stalled) << name;
  EXPECT_LT(r.result.sim_time_s, s.def.simulation.max_time) << name;
  EXPECT_EQ(r.result.ticks, r.hashes.size()) << name;
  // Reached means c_F within tol_waypoint (0.2 m) of the goal.
  EXPECT_LT((r.final_cf - s.def.goal).norm(), s.def.control.tol_waypoint + 0.02) << name;
  EXPECT_LT(r.max_distortion, 0.05) << name;
  EXPECT_EQ(r.contacts, 0u) << name;
}

TEST(LocalRun, OpenFieldReachesTheGoal) { expect_reaches_goal("open_field"); }

TEST(LocalRun, CorridorReachesTheGoal) { expect_reaches_goal("corridor"); }

TEST(LocalRun, SheepdogConfigComesFromTheScenario) {
  const Scenario& s = open_field();
  const SheepdogConfig c = sheepdog_config(s);
  ASSERT_GE(c.waypoints.size(), 2u);
  // The first waypoint is the centre of the cell holding c_F(0) = (2,2): cell [20, 20] -> (2.05, 2.05).
  expect_vec(c.waypoints.front(), 2.05, 2.05);
  expect_vec(c.goal, 13.0, 13.0);
  EXPECT_NEAR(c.R_F, std::sqrt(2.0) / 2.0, 1e-9);
  EXPECT_EQ(c.speed, 1.0);
}

TEST(LocalRun, TwoRunsAreBitwiseIdentical) {
  const Scenario& s = open_field();
  const RunRecord a = record_run(s);
  const RunRecord b = record_run(s);
  ASSERT_FALSE(a.hashes.empty());
  EXPECT_EQ(a.result.ticks, b.result.ticks);
  ASSERT_EQ(a.hashes.size(), b.hashes.size());
  std::size_t first_diff = a.hashes.size();
  for (std::size_t k = 0; k < a.hashes.size(); ++k)
    if (a.hashes[k] != b.hashes[k]) {
      first_diff = k;
      break;
    }
  EXPECT_EQ(first_diff, a.hashes.size()) << "trajectories differ from tick " << first_diff;
  // And the trajectory is not trivially constant: the hashes change over the run.
  EXPECT_NE(a.hashes.front(), a.hashes.back());
}

}  // namespace
}  // namespace herd
