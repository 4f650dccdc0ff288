// The lockstep deadline and the loss bookkeeping from sequence numbers, with hand-worked values.
#include "herd/deadline.hpp"
#include "herd/link_stats.hpp"

#include <gtest/gtest.h>

namespace herd {
namespace {

AdaptiveDeadline::Params adaptive() {
  AdaptiveDeadline::Params p;
  p.multiple = 3.0;
  p.floor_ms = 5.0;
  p.ceiling_ms = 1000.0;
  p.window = 100;
  p.min_samples = 32;
  return p;
}

TEST(AdaptiveDeadline, StaysAtTheCeilingUntilItHasSeenEnough) {
  AdaptiveDeadline d(adaptive());
  for (int i = 0; i < 31; ++i) d.add_rtt_us(10000.0);
  EXPECT_DOUBLE_EQ(d.deadline_ms(), 1000.0);
}

TEST(AdaptiveDeadline, IsThreeTimesTheP95) {
  AdaptiveDeadline d(adaptive());
  // The deadline is recomputed every 16 samples once 32 are in: at samples 47, 63, 79, 95, 111.
  // After 111 samples of 1..111 ms the window of 100 holds 12..111 ms; the p95 by selection is
  // the element at index floor(0.95 * 99) = 94, i.e. 12 + 94 = 106 ms; 3 x 106 = 318 ms.
  for (int i = 1; i <= 111; ++i) d.add_rtt_us(i * 1000.0);
  EXPECT_DOUBLE_EQ(d.deadline_ms(), 318.0);
}

TEST(AdaptiveDeadline, NeverBelowTheFloorNorAboveTheCeiling) {
  AdaptiveDeadline fast(adaptive());
  for (int i = 0; i < 64; ++i) fast.add_rtt_us(200.0);  // 3 x 0.2 ms = 0.6 ms < 5 ms
  EXPECT_DOUBLE_EQ(fast.deadline_ms(), 5.0);
  AdaptiveDeadline slow(adaptive());
  for (int i = 0; i < 64; ++i) slow.add_rtt_us(2e6);  // 3 x 2 s > 1 s
  EXPECT_DOUBLE_EQ(slow.deadline_ms(), 1000.0);
}

TEST(AdaptiveDeadline, ForgetsOldRoundTrips) {
  AdaptiveDeadline d(adaptive());
  for (int i = 0; i < 100; ++i) d.add_rtt_us(100000.0);  // 100 ms -> 300 ms
  EXPECT_DOUBLE_EQ(d.deadline_ms(), 300.0);
  for (int i = 0; i < 112; ++i) d.add_rtt_us(10000.0);  // the window now holds only 10 ms
  EXPECT_DOUBLE_EQ(d.deadline_ms(), 30.0);
}

TEST(AdaptiveDeadline, AFixedDeadlineDoesNotMove) {
  AdaptiveDeadline::Params p = adaptive();
  p.floor_ms = p.ceiling_ms = 50.0;
  AdaptiveDeadline d(p);
  for (int i = 0; i < 200; ++i) d.add_rtt_us(1e6);
  EXPECT_DOUBLE_EQ(d.deadline_ms(), 50.0);
}

TEST(SequenceTracker, CountsGapsAsLosses) {
  SequenceTracker t;
  for (std::uint64_t s : {1, 2, 5, 6, 9}) t.received(s);  // 3, 4, 7, 8 lost
  EXPECT_EQ(t.received(), 5u);
  EXPECT_EQ(t.lost(), 4u);
  EXPECT_EQ(t.sent(), 9u);
}

TEST(SequenceTracker, ARestartedSenderStartsANewStream) {
  SequenceTracker t;
  for (std::uint64_t s : {1, 2, 4}) t.received(s);  // 3 lost
  for (std::uint64_t s : {1, 2, 3}) t.received(s);  // a new process counts from 1 again
  EXPECT_EQ(t.received(), 6u);
  EXPECT_EQ(t.lost(), 1u);
}

TEST(ReportedCounts, KeepsTheTotalsOfEarlierProcesses) {
  ReportedCounts c;
  c.report(10, 1);
  c.report(20, 3);  // cumulative: the latest report replaces the one before
  EXPECT_EQ(c.received(), 20u);
  EXPECT_EQ(c.lost(), 3u);
  c.report(4, 0);   // the count went back: a restarted agent
  EXPECT_EQ(c.received(), 24u);
  EXPECT_EQ(c.lost(), 3u);
}

}  // namespace
}  // namespace herd
