// The sensing rule of MODEL.md section 3, checked from outside: a DDS tap listens to the
// observations the world sends to a follower and to a coleader during a real run.
#include "harness.hpp"
#include "sensing_check.hpp"

#include "herd/dds/node.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <map>
#include <mutex>

namespace herd::test {
namespace {

TEST(Sensing, FollowerNeverSeesTheSheepdogAndAColeaderOnlyInside2RF) {
  const int domain = 31;
  std::mutex mutex;
  std::map<int, std::vector<Seen>> seen;
  dds::Node tap(domain, "sensing-tap");
  for (int id : {1, 4}) {
    tap.reader<msg::ObservationPubSubType>(
        dds::observation_topic(id), tap.per_tick(dds::kObservationReader),
        [&, id](msg::Observation& o, const dds::fdds::SampleInfo&) {
          Seen s{o.tick(), o.sees_sheepdog(), {o.sheepdog().x(), o.sheepdog().y()}, {o.c_F().x(), o.c_F().y()}, {}};
          for (const auto& n : o.neighbours()) s.neighbours.insert(n.id());
          std::lock_guard<std::mutex> lock(mutex);
          seen[id].push_back(s);
        });
  }
  const std::string dir = fresh_dir("sensing");
  const Result r = run({bin("herd"), "run", "--transport", "udp", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                        std::to_string(domain), "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_trajectory(dir + "/trajectory.csv");
  const double two_R_F = 2.0 * read_json(dir + "/plan.json")["R_F"].get<double>();

  std::lock_guard<std::mutex> lock(mutex);
  // The tap joins as a reader like any other; it must have heard most of the run.
  ASSERT_GT(seen[4].size(), rows.size() * 9 / 10);
  ASSERT_GT(seen[1].size(), rows.size() * 9 / 10);
  expect_follower("sheep-4", seen[4], {1, 3});
  const SensingCounts c = expect_coleader("sheep-1", seen[1], {2}, rows, two_R_F);
  EXPECT_GT(c.inside, 100);   // the rule was exercised both ways
  EXPECT_GT(c.outside, 100);
}

}  // namespace
}  // namespace herd::test
