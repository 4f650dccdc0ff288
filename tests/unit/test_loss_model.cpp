// Unit tests of the link loss and delay model: measured loss ratios match the specified ones,
// Gilbert-Elliott losses come in bursts, and every decision is a deterministic function of its keys.
#include "herd/loss_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

using namespace herd;

namespace {

constexpr int kMessages = 100000;

LinkFault bernoulli(double p_loss) {
  LinkFault f;
  f.loss.model = LossSpec::Model::Bernoulli;
  f.loss.p_loss = p_loss;
  return f;
}

LinkFault gilbert_elliott(double p, double r, double loss_in_bad = 1.0, double loss_in_good = 0.0) {
  LinkFault f;
  f.loss.model = LossSpec::Model::GilbertElliott;
  f.loss.p = p;
  f.loss.r = r;
  f.loss.loss_in_bad = loss_in_bad;
  f.loss.loss_in_good = loss_in_good;
  return f;
}

const std::uint64_t kSeed = link_seed(7, "world", "sheep-1");

// First arrivals of sequences 1..n of one stream: true where the message is dropped.
std::vector<bool> first_arrivals(LinkModel& m, int n, std::uint64_t stream = 1) {
  std::vector<bool> out;
  for (int s = 1; s <= n; ++s) out.push_back(m.drop_data(stream, static_cast<std::uint64_t>(s), 0));
  return out;
}

double ratio(const std::vector<bool>& drops) {
  return static_cast<double>(std::count(drops.begin(), drops.end(), true)) / static_cast<double>(drops.size());
}

// Mean length of the runs of consecutive drops.
double mean_burst(const std::vector<bool>& drops) {
  int bursts = 0, lost = 0;
  for (std::size_t k = 0; k < drops.size(); ++k) {
    if (!drops[k]) continue;
    ++lost;
    if (k == 0 || !drops[k - 1]) ++bursts;
  }
  return bursts == 0 ? 0.0 : static_cast<double>(lost) / bursts;
}

}  // namespace

// ---- the hash ----

TEST(Mix, ToUnitRange) {
  EXPECT_EQ(to_unit(0), 0.0);
  EXPECT_LT(to_unit(std::numeric_limits<std::uint64_t>::max()), 1.0);
  EXPECT_GT(to_unit(std::numeric_limits<std::uint64_t>::max()), 1.0 - 1e-15);
  EXPECT_DOUBLE_EQ(to_unit(std::uint64_t{1} << 63), 0.5);
}

TEST(Mix, DeterministicAndSpread) {
  EXPECT_EQ(mix(1, 2), mix(1, 2));
  EXPECT_NE(mix(1, 2), mix(2, 1));
  EXPECT_NE(mix(0, 0), 0u);
  EXPECT_EQ(mix("sheep-1", 5), mix("sheep-1", 5));
  EXPECT_NE(mix("sheep-1", 5), mix("sheep-2", 5));
  // Consecutive keys give unrelated words: no collisions, and a mean near 0.5 in [0, 1).
  std::set<std::uint64_t> seen;
  double sum = 0.0;
  for (std::uint64_t k = 0; k < 10000; ++k) {
    seen.insert(mix(42, k));
    sum += to_unit(mix(42, k));
  }
  EXPECT_EQ(seen.size(), 10000u);
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.01);
}

TEST(Mix, LinkSeedDependsOnBothEndsAndTheirOrder) {
  EXPECT_EQ(link_seed(7, "world", "sheep-1"), link_seed(7, "world", "sheep-1"));
  EXPECT_NE(link_seed(7, "world", "sheep-1"), link_seed(7, "sheep-1", "world"));
  EXPECT_NE(link_seed(7, "world", "sheep-1"), link_seed(7, "world", "sheep-2"));
  EXPECT_NE(link_seed(7, "world", "sheep-1"), link_seed(8, "world", "sheep-1"));
}

// ---- Bernoulli ----

TEST(LinkModel, BernoulliRatio) {
  for (double p : {0.1, 0.3}) {
    LinkModel m(bernoulli(p), kSeed);
    EXPECT_NEAR(ratio(first_arrivals(m, kMessages)), p, 0.005) << "p_loss " << p;
  }
  LinkModel never(bernoulli(0.0), kSeed), always(bernoulli(1.0), kSeed);
  EXPECT_EQ(ratio(first_arrivals(never, 1000)), 0.0);
  EXPECT_EQ(ratio(first_arrivals(always, 1000)), 1.0);
}

TEST(LinkModel, BernoulliAttemptsAreIndependent) {
  LinkModel m(bernoulli(0.3), kSeed);
  int both = 0;
  std::uint32_t worst = 0;
  for (std::uint64_t s = 1; s <= static_cast<std::uint64_t>(kMessages); ++s) {
    if (m.drop_data(1, s, 0) && m.drop_data(1, s, 1)) ++both;
    std::uint32_t attempt = 0;
    while (m.drop_data(1, s, attempt)) ++attempt;
    worst = std::max(worst, attempt);
  }
  // Lost twice in a row with probability 0.3^2 = 0.09; every sample gets through eventually,
  // after at most a dozen attempts here (0.3^12 * 1e5 ~ 0.05).
  EXPECT_NEAR(static_cast<double>(both) / kMessages, 0.09, 0.005);
  EXPECT_GE(worst, 5u);
  EXPECT_LE(worst, 12u);
}

// ---- Gilbert-Elliott ----

TEST(LinkModel, GilbertElliottRatioAndBursts) {
  const LinkFault f = gilbert_elliott(0.05, 0.5);
  LinkModel m(f, kSeed);
  const std::vector<bool> drops = first_arrivals(m, kMessages);
  EXPECT_NEAR(ratio(drops), f.loss.mean_loss(), 0.01);
  // loss_in_bad = 1, loss_in_good = 0: a burst is a stay in the bad state, of mean length 1 / r.
  EXPECT_NEAR(mean_burst(drops), 1.0 / 0.5, 0.2 * 2.0);

  // Bernoulli loss of the same mean has far shorter bursts: 1 / (1 - 0.0909) ~ 1.1.
  LinkModel flat(bernoulli(f.loss.mean_loss()), kSeed);
  const std::vector<bool> flat_drops = first_arrivals(flat, kMessages);
  EXPECT_NEAR(mean_burst(flat_drops), 1.0 / (1.0 - f.loss.mean_loss()), 0.05);
  EXPECT_GT(mean_burst(drops), 1.5 * mean_burst(flat_drops));
}

TEST(LinkModel, GilbertElliottLongBursts) {
  const LinkFault f = gilbert_elliott(0.01, 0.1);
  LinkModel m(f, kSeed);
  const std::vector<bool> drops = first_arrivals(m, kMessages);
  EXPECT_NEAR(ratio(drops), f.loss.mean_loss(), 0.01);
  EXPECT_NEAR(mean_burst(drops), 10.0, 0.2 * 10.0);
}

TEST(LinkModel, GilbertElliottPartialLossInStates) {
  const LinkFault f = gilbert_elliott(0.1, 0.3, 0.6, 0.02);
  LinkModel m(f, kSeed);
  EXPECT_NEAR(ratio(first_arrivals(m, kMessages)), f.loss.mean_loss(), 0.01);
}

TEST(LinkModel, GilbertElliottStateDoesNotDependOnArrivalOrder) {
  const LinkFault f = gilbert_elliott(0.05, 0.5);
  LinkModel in_order(f, kSeed), shuffled(f, kSeed);
  const std::vector<bool> expected = first_arrivals(in_order, 2000);
  // The last sample first, then the others backwards: all within the remembered window.
  std::vector<bool> got(2000);
  for (int s = 2000; s >= 1; --s) got[s - 1] = shuffled.drop_data(1, static_cast<std::uint64_t>(s), 0);
  EXPECT_EQ(got, expected);
}

TEST(LinkModel, GilbertElliottRetransmissionKeepsItsState) {
  // p = 1, r = 0: the chain turns bad at the first step and stays there.
  LinkModel m(gilbert_elliott(1.0, 0.0, 1.0, 0.0), kSeed);
  EXPECT_TRUE(m.drop_data(1, 5000, 0));
  EXPECT_TRUE(m.drop_data(1, 5000, 7));  // retransmission: same (bad) state
  EXPECT_TRUE(m.drop_data(1, 905, 1));   // the oldest remembered: 5000 - 4095
  EXPECT_FALSE(m.drop_data(1, 904, 1));  // forgotten: treated as good
  EXPECT_FALSE(m.drop_data(1, 1, 0));
  // Another stream has a chain of its own.
  EXPECT_TRUE(m.drop_data(2, 1, 0));
}

TEST(LinkModel, GilbertElliottRetransmissionsInTheGoodStateGetThrough) {
  // Some loss in both states: a retransmission draws again with the state of its sequence.
  LinkModel m(gilbert_elliott(0.05, 0.5, 0.5, 0.1), kSeed);
  std::uint32_t worst = 0;
  for (std::uint64_t s = 1; s <= 10000; ++s) {
    std::uint32_t attempt = 0;
    while (m.drop_data(1, s, attempt)) ++attempt;
    worst = std::max(worst, attempt);
  }
  EXPECT_LE(worst, 20u);
}

// ---- determinism ----

TEST(LinkModel, SameSeedSameDecisions) {
  for (const LinkFault& f : {bernoulli(0.3), gilbert_elliott(0.05, 0.5)}) {
    LinkModel a(f, kSeed), b(f, kSeed);
    EXPECT_EQ(first_arrivals(a, 5000), first_arrivals(b, 5000));
    std::vector<bool> oa, ob;
    for (int k = 0; k < 5000; ++k) {
      oa.push_back(a.drop_other());
      ob.push_back(b.drop_other());
    }
    EXPECT_EQ(oa, ob);
  }
}

TEST(LinkModel, DifferentSeedOrStreamDifferentDecisions) {
  for (const LinkFault& f : {bernoulli(0.3), gilbert_elliott(0.05, 0.5)}) {
    LinkModel a(f, kSeed), b(f, link_seed(8, "world", "sheep-1")), c(f, link_seed(7, "world", "sheep-2"));
    const std::vector<bool> base = first_arrivals(a, 5000);
    EXPECT_NE(base, first_arrivals(b, 5000));
    EXPECT_NE(base, first_arrivals(c, 5000));
    EXPECT_NE(base, first_arrivals(a, 5000, 2));  // another writer on the same link
  }
}

TEST(LinkModel, DataDecisionsDoNotDependOnOtherTraffic) {
  const LinkFault f = bernoulli(0.3);
  LinkModel quiet(f, kSeed), busy(f, kSeed);
  std::vector<bool> q, b;
  for (std::uint64_t s = 1; s <= 2000; ++s) {
    q.push_back(quiet.drop_data(1, s, 0));
    busy.drop_other();
    busy.delay_ms(s);
    b.push_back(busy.drop_data(1, s, 0));
  }
  EXPECT_EQ(q, b);
}

// ---- other messages ----

TEST(LinkModel, DropOtherRatio) {
  for (const LinkFault& f : {bernoulli(0.1), bernoulli(0.3), gilbert_elliott(0.05, 0.5), gilbert_elliott(0.1, 0.3, 0.6, 0.02)}) {
    LinkModel m(f, kSeed);
    int lost = 0;
    for (int k = 0; k < kMessages; ++k) lost += m.drop_other() ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(lost) / kMessages, f.loss.mean_loss(), 0.01);
  }
}

TEST(LinkModel, DropOtherGilbertElliottIsBursty) {
  LinkModel m(gilbert_elliott(0.05, 0.5), kSeed);
  std::vector<bool> drops;
  for (int k = 0; k < kMessages; ++k) drops.push_back(m.drop_other());
  EXPECT_NEAR(mean_burst(drops), 2.0, 0.4);
}

// ---- delay ----

TEST(LinkModel, DelayWithinJitterAroundMean) {
  LinkFault f;
  f.delay_ms = 20.0;
  f.jitter_ms = 5.0;
  LinkModel m(f, kSeed);
  double sum = 0.0, lo = 1e9, hi = -1e9;
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(kMessages); ++k) {
    const double d = m.delay_ms(k);
    sum += d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  EXPECT_GE(lo, 15.0);
  EXPECT_LE(hi, 25.0);
  EXPECT_LT(lo, 15.1);  // the whole range is used
  EXPECT_GT(hi, 24.9);
  EXPECT_NEAR(sum / kMessages, 20.0, 0.05);
  EXPECT_EQ(m.delay_ms(12345), m.delay_ms(12345));  // keyed, not sequential
}

TEST(LinkModel, DelayWithoutJitterOrWithoutDelay) {
  LinkFault fixed;
  fixed.delay_ms = 20.0;
  LinkModel m(fixed, kSeed);
  for (std::uint64_t k = 0; k < 100; ++k) EXPECT_EQ(m.delay_ms(k), 20.0);
  LinkModel none(bernoulli(0.5), kSeed);
  for (std::uint64_t k = 0; k < 100; ++k) EXPECT_EQ(none.delay_ms(k), 0.0);
}

// ---- no loss model ----

TEST(LinkModel, ModelNoneNeverDrops) {
  LinkFault f;  // delay only
  f.delay_ms = 10.0;
  LinkModel m(f, kSeed);
  for (std::uint64_t s = 1; s <= 10000; ++s) {
    EXPECT_FALSE(m.drop_data(1, s, 0));
    EXPECT_FALSE(m.drop_data(1, s, 3));
    EXPECT_FALSE(m.drop_other());
  }
  EXPECT_EQ(m.fault().loss.model, LossSpec::Model::None);
}
