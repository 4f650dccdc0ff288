// Unit tests of the network in simulated time: delivery ticks from the seed, the rounding to
// ticks, reordering by jitter, the newest-arrived rule, loss and repair, and the local run on it.
#include "herd/fault_plan.hpp"
#include "herd/fault_schedule.hpp"
#include "herd/local_run.hpp"
#include "herd/scenario.hpp"
#include "herd/sim_network.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace herd {
namespace {

const std::vector<std::string> kProcesses = process_names(4);

FaultPlan plan_of(const std::string& links, std::uint64_t seed = 3) {
  return parse_fault_file("faults:\n  seed: " + std::to_string(seed) + "\n  links:\n" + links, "plan.yaml", kProcesses);
}

std::vector<std::optional<std::uint64_t>> arrivals(const FaultPlan& plan, SimDelivery d, int n,
                                                   const std::string& from = "world", const std::string& to = "sheep-1") {
  SimNetwork net(plan, 0.01, d);
  std::vector<std::optional<std::uint64_t>> out;
  for (int k = 0; k < n; ++k) out.push_back(net.arrival(from, to, k));
  return out;
}

TEST(SimNetwork, DelayRoundsUpToWholeTicks) {
  EXPECT_EQ(delay_ticks(0.0, 0.01), 0u);
  EXPECT_EQ(delay_ticks(100.0, 0.01), 10u);  // exactly 10 ticks, not 11 by rounding
  EXPECT_EQ(delay_ticks(100.0, 0.02), 5u);
  EXPECT_EQ(delay_ticks(1.0, 0.01), 1u);     // any delay at all misses the tick it was sent at
  EXPECT_EQ(delay_ticks(10.5, 0.01), 2u);
}

TEST(SimNetwork, ClockKeyIsReadAndWrittenBack) {
  const FaultPlan p = plan_of("    - {from: any, to: any, delay_ms: 100, clock: simulated}\n    - {from: any, to: any}\n");
  ASSERT_EQ(p.links.size(), 2u);
  EXPECT_EQ(p.links[0].clock, LinkClock::Simulated);
  EXPECT_EQ(p.links[1].clock, LinkClock::Wall);
  EXPECT_EQ(parse_fault_file(to_yaml(p), "again.yaml", kProcesses).links[0].clock, LinkClock::Simulated);
  EXPECT_TRUE(has_simulated_links(p));
  EXPECT_TRUE(has_wire_faults(p));
  try {
    plan_of("    - {from: any, to: any, clock: simulate}\n");
    FAIL() << "clock: simulate was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "faults.links[0].clock") << e.what();
    EXPECT_NE(std::string(e.what()).find("wall or simulated"), std::string::npos) << e.what();
  }
}

TEST(SimNetwork, ConstantDelayArrivesThatManyTicksLater) {
  const auto a = arrivals(plan_of("    - {from: any, to: any, delay_ms: 100, clock: simulated}\n"), SimDelivery::Reliable, 50);
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k]);
    EXPECT_EQ(*a[k], k + 10);
  }
}

TEST(SimNetwork, WallRulesLeaveTheLinkCleanHere) {
  const FaultPlan p = plan_of("    - {from: world, to: any, delay_ms: 100}\n    - {from: any, to: any, delay_ms: 50, clock: simulated}\n");
  EXPECT_EQ(*arrivals(p, SimDelivery::Reliable, 1, "world", "sheep-1")[0], 0u);     // the first rule is the wire's
  EXPECT_EQ(*arrivals(p, SimDelivery::Reliable, 1, "sheep-1", "world")[0], 5u);
}

TEST(SimNetwork, ArrivalsDependOnTheSeedAloneNotOnCallOrder) {
  const FaultPlan p = plan_of("    - {from: any, to: any, delay_ms: 50, jitter_ms: 40, loss: 0.2, clock: simulated}\n");
  const auto once = arrivals(p, SimDelivery::BestEffort, 500);
  EXPECT_EQ(once, arrivals(p, SimDelivery::BestEffort, 500));
  // Interleaving another link's messages changes nothing on this one.
  SimNetwork net(p, 0.01, SimDelivery::BestEffort);
  for (int k = 0; k < 500; ++k) {
    net.arrival("sheep-2", "world", k);
    EXPECT_EQ(net.arrival("world", "sheep-1", k), once[k]) << "message " << k;
  }
  const FaultPlan other = plan_of("    - {from: any, to: any, delay_ms: 50, jitter_ms: 40, loss: 0.2, clock: simulated}\n", 4);
  EXPECT_NE(once, arrivals(other, SimDelivery::BestEffort, 500));
}

TEST(SimNetwork, JitterStaysInItsBandAndReorders) {
  const auto a = arrivals(plan_of("    - {from: any, to: any, delay_ms: 50, jitter_ms: 40, clock: simulated}\n"),
                          SimDelivery::Reliable, 1000);
  int reordered = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k]);
    EXPECT_GE(*a[k], k + 1);
    EXPECT_LE(*a[k], k + 9);
    if (k > 0 && *a[k] < *a[k - 1]) ++reordered;
  }
  EXPECT_GT(reordered, 50);
}

TEST(SimNetwork, BestEffortLosesAtTheRateReliableRepairsLate) {
  const FaultPlan p = plan_of("    - {from: any, to: any, delay_ms: 20, loss: 0.1, clock: simulated}\n");
  const auto best = arrivals(p, SimDelivery::BestEffort, 20000);
  const auto reliable = arrivals(p, SimDelivery::Reliable, 20000);
  int lost = 0, repaired = 0;
  for (std::size_t k = 0; k < best.size(); ++k) {
    ASSERT_TRUE(reliable[k]) << "reliable lost message " << k;
    if (!best[k]) {
      ++lost;
      // One repair: one tick to see the gap, and the round trip (2 x 20 ms), on top of 20 ms.
      if (*reliable[k] == k + 7) ++repaired;
      EXPECT_GE(*reliable[k], k + 7);
    } else {
      EXPECT_EQ(*best[k], k + 2);
      EXPECT_EQ(*reliable[k], k + 2);
    }
  }
  EXPECT_NEAR(lost / 20000.0, 0.1, 0.01);
  EXPECT_GT(repaired, lost * 8 / 10);  // most repairs take one attempt (90 %)
}

TEST(SimNetwork, GilbertElliottLosesInBursts) {
  const auto a = arrivals(plan_of("    - {from: any, to: any, loss: {model: gilbert_elliott, p: 0.02, r: 0.2}, clock: simulated}\n"),
                          SimDelivery::BestEffort, 50000);
  int lost = 0, runs = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!a[k]) {
      ++lost;
      if (k == 0 || a[k - 1]) ++runs;
    }
  EXPECT_NEAR(lost / 50000.0, 0.02 / 0.22, 0.02);
  EXPECT_GT(double(lost) / runs, 3.0);  // mean burst 1 / r = 5
}

TEST(DelayLine, TheNewestArrivedWinsOnceAndOlderOnesAreNeverUsed) {
  DelayLine<int> line;
  line.send(0, 5, 100);
  line.send(1, 3, 101);  // overtakes message 0
  line.send(2, 9, 102);
  EXPECT_FALSE(line.take(2));
  auto got = line.take(3);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->sent, 1u);
  EXPECT_EQ(got->payload, 101);
  EXPECT_FALSE(line.take(5)) << "message 0 arrived after a newer one: never used";
  EXPECT_FALSE(line.take(8));
  line.send(3, 8, 103);
  got = line.take(9);  // 2 and 3 both there: 3 was sent last
  ASSERT_TRUE(got);
  EXPECT_EQ(got->payload, 103);
  EXPECT_EQ(line.in_flight(), 0u);
}

TEST(FaultSchedule, FaultsActAtTheFirstTickAtOrAfterTheirTime) {
  EXPECT_EQ(first_tick_at(0.0, 0.01), 0u);
  EXPECT_EQ(first_tick_at(5.0, 0.01), 500u);
  EXPECT_EQ(first_tick_at(5.005, 0.01), 501u);
  for (double t : {0.07, 1.1, 2.3, 10.0, 12.34})  // the supervisor's test: tick * dt >= t
    EXPECT_TRUE(first_tick_at(t, 0.01) * 0.01 >= t && (first_tick_at(t, 0.01) - 1) * 0.01 < t) << t;
  FaultPlan plan;
  plan.crashes.push_back({"sheepdog", 5.0, 2.0});
  plan.crashes.push_back({"world", 1.0, 1.0});  // the world's own crash is not for the schedule
  plan.partitions.push_back({{"sheep-2"}, 3.0, 3.5});
  const FaultSchedule s(plan, 0.01);
  EXPECT_TRUE(s.at(100).empty());
  ASSERT_EQ(s.at(500).size(), 1u);
  EXPECT_FALSE(s.at(500)[0].up);
  EXPECT_EQ(s.at(500)[0].agent, 0);
  ASSERT_EQ(s.at(700).size(), 1u);
  EXPECT_TRUE(s.at(700)[0].up && s.at(700)[0].restart);
  ASSERT_EQ(s.at(350).size(), 1u);
  EXPECT_TRUE(s.at(350)[0].up && !s.at(350)[0].restart);
  EXPECT_EQ(s.at(300)[0].agent, 2);
  EXPECT_TRUE(s.has_change(300) && !s.has_change(301));
  EXPECT_TRUE(s.involves(2) && !s.involves(1));
}

Scenario open_field() {
  std::ifstream in(std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return build_scenario(parse_scenario(ss.str(), "open_field.yaml"));
}

struct LocalTrack {
  LocalRunResult result;
  std::vector<Vec2> dog;
};

LocalTrack run_with(const Scenario& s, const FaultPlan* plan) {
  LocalTrack r;
  LocalRunHooks hooks;
  hooks.plan = plan;
  hooks.on_tick_start = [&](const WorldModel& w, const SheepdogStep&) { r.dog.push_back(w.position(kSheepdogId)); };
  r.result = run_local(s, hooks);
  return r;
}

TEST(SimNetwork, LocalRunWithoutDelayIsTheRunWithoutPlan) {
  const Scenario s = open_field();
  const FaultPlan zero = plan_of("    - {from: any, to: any, delay_ms: 0, loss: 0, clock: simulated}\n");
  const LocalTrack plain = run_with(s, nullptr), simulated = run_with(s, &zero);
  EXPECT_EQ(plain.result.ticks, simulated.result.ticks);
  EXPECT_EQ(plain.dog, simulated.dog);
}

TEST(SimNetwork, LocalRunFeelsTheDelayAndRepeats) {
  const Scenario s = open_field();
  const FaultPlan delayed = plan_of("    - {from: any, to: any, delay_ms: 100, clock: simulated}\n");
  const LocalTrack plain = run_with(s, nullptr), a = run_with(s, &delayed), b = run_with(s, &delayed);
  EXPECT_NE(plain.dog, a.dog);
  EXPECT_EQ(a.dog, b.dog);
  EXPECT_EQ(a.result.ticks, b.result.ticks);
}

}  // namespace
}  // namespace herd
