// The sensing rule of MODEL.md section 3, checked from outside: a DDS tap listens to the
// observations the world sends to a follower and to a coleader during a real run.
#include "harness.hpp"

#include "herd/dds/node.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace herd::test {
namespace {

struct Seen {
  std::uint64_t tick;
  bool sees_sheepdog;
  std::set<int> neighbours;
};

struct Row {
  double cf_x, cf_y, dog_x, dog_y;
};

std::vector<Row> read_trajectory(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string t, cx, cy, dx, dy;
    std::getline(f, t, ',');
    std::getline(f, cx, ',');
    std::getline(f, cy, ',');
    std::getline(f, dx, ',');
    std::getline(f, dy, ',');
    rows.push_back({std::stod(cx), std::stod(cy), std::stod(dx), std::stod(dy)});
  }
  return rows;
}

TEST(Sensing, FollowerNeverSeesTheSheepdogAndAColeaderOnlyInside2RF) {
  const int domain = 31;
  std::mutex mutex;
  std::map<int, std::vector<Seen>> seen;
  dds::Node tap(domain, "sensing-tap");
  for (int id : {1, 4}) {
    tap.reader<msg::ObservationPubSubType>(
        dds::observation_topic(id), tap.per_tick(dds::kObservationReader),
        [&, id](msg::Observation& o, const dds::fdds::SampleInfo&) {
          Seen s{o.tick(), o.sees_sheepdog(), {}};
          for (const auto& n : o.neighbours()) s.neighbours.insert(n.id());
          std::lock_guard<std::mutex> lock(mutex);
          seen[id].push_back(s);
        });
  }
  const std::string dir = fresh_dir("sensing");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                        std::to_string(domain), "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_trajectory(dir + "/trajectory.csv");
  const double two_R_F = 2.0 * read_json(dir + "/plan.json")["R_F"].get<double>();

  std::lock_guard<std::mutex> lock(mutex);
  // The tap joins as a reader like any other; it must have heard most of the run.
  ASSERT_GT(seen[4].size(), rows.size() * 9 / 10);
  ASSERT_GT(seen[1].size(), rows.size() * 9 / 10);
  for (const Seen& s : seen[4]) {
    ASSERT_FALSE(s.sees_sheepdog) << "ordinary follower sheep-4 got the sheepdog at tick " << s.tick;
    ASSERT_EQ(s.neighbours, (std::set<int>{1, 3})) << "tick " << s.tick;
  }
  int inside = 0, outside = 0;
  for (const Seen& s : seen[1]) {
    ASSERT_EQ(s.neighbours, (std::set<int>{2})) << "tick " << s.tick;
    ASSERT_LT(s.tick, rows.size());
    const Row& row = rows[s.tick];
    const double d = std::hypot(row.dog_x - row.cf_x, row.dog_y - row.cf_y);
    if (std::abs(d - two_R_F) < 1e-4) continue;  // the CSV's rounding cannot decide these
    ASSERT_EQ(s.sees_sheepdog, d < two_R_F) << "coleader sheep-1 at tick " << s.tick << ", distance " << d;
    (d < two_R_F ? inside : outside)++;
  }
  EXPECT_GT(inside, 100);   // the rule was exercised both ways
  EXPECT_GT(outside, 100);
}

}  // namespace
}  // namespace herd::test
