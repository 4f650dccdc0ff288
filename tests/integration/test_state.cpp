// herd/state, checked from outside during a real lockstep run: at most about 30 samples per wall
// second however fast the world ticks, each one equal to trajectory.csv's row of its tick, the
// last one at the run's last tick.
#include "harness.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/node.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"
#include "herd/run_files.hpp"
#include "herd/sheepdog_controller.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <mutex>

namespace herd::test {
namespace {

struct Heard {
  std::int64_t at_ns;
  msg::WorldState state;
};

TEST(StateTopic, BoundedInWallTimeAndEqualToTheTrajectory) {
  const int domain = 124;
  std::mutex mutex;
  std::vector<Heard> heard;
  dds::Node observer(domain, "state-observer");
  observer.reader<msg::WorldStatePubSubType>(dds::kStateTopic, dds::kStateReader,
                                             [&](msg::WorldState& s, const dds::fdds::SampleInfo&) {
                                               std::lock_guard<std::mutex> lock(mutex);
                                               heard.push_back({now_ns(), s});
                                             });
  const std::string dir = fresh_dir("state_topic");
  const Result r = run({bin("herd"), "run", "--transport", "udp", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                        std::to_string(domain), "--mode", "lockstep", "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const RunTrajectory tr = load_run_dir(dir).trajectory;
  const nlohmann::json summary = read_json(dir + "/summary.json");

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(heard.size(), 5u) << "a run of " << summary["wall_time_s"] << " s wall time";
  // The world ticks thousands of times a second in lockstep; the state comes at about 30 Hz.
  const double span_s = (heard.back().at_ns - heard.front().at_ns) / 1e9;
  EXPECT_LE(heard.size(), span_s * 30.0 + 3) << heard.size() << " samples in " << span_s << " s";
  EXPECT_LT(heard.size(), tr.t.size() / 10) << "one state per tick or so: the rate is not bounded";
  std::uint64_t last_tick = 0;
  for (const Heard& h : heard) {
    const msg::WorldState& s = h.state;
    ASSERT_LT(s.tick(), tr.t.size());
    EXPECT_GE(s.tick(), last_tick);
    last_tick = s.tick();
    EXPECT_DOUBLE_EQ(s.t(), tr.t[s.tick()]);
    EXPECT_EQ(to_string(dds::from_msg(s.phase())), tr.phase[s.tick()]) << "tick " << s.tick();
    EXPECT_EQ(s.waypoint(), tr.waypoint[s.tick()]);
    EXPECT_EQ(s.run_dir(), std::filesystem::absolute(dir).lexically_normal().string());
    ASSERT_EQ(s.bodies().size(), tr.sheep_ids.size() + 1);
    EXPECT_NEAR(s.bodies()[0].position().x(), tr.dog[s.tick()].x(), 1e-6);
    EXPECT_NEAR(s.bodies()[0].position().y(), tr.dog[s.tick()].y(), 1e-6);
    for (std::size_t k = 0; k < tr.sheep_ids.size(); ++k) {
      EXPECT_EQ(s.bodies()[k + 1].id(), tr.sheep_ids[k]);
      EXPECT_TRUE(s.bodies()[k + 1].up());
      EXPECT_NEAR(s.bodies()[k + 1].position().x(), tr.sheep[s.tick()][k].x(), 1e-6);
      EXPECT_NEAR(s.bodies()[k + 1].position().y(), tr.sheep[s.tick()][k].y(), 1e-6);
    }
    EXPECT_NEAR(s.c_F().x(), tr.c_F[s.tick()].x(), 1e-6);
    EXPECT_NEAR(s.distortion(), tr.distortion[s.tick()], 1e-4);
  }
  EXPECT_EQ(heard.back().state.tick(), tr.t.size() - 1) << "the world's last state is its last tick";
  EXPECT_GT(heard.back().state.real_time_factor(), 1.0);
}

}  // namespace
}  // namespace herd::test
