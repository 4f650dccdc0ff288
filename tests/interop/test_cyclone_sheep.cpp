// Another vendor as an agent: cyclone_sheep (C, Eclipse Cyclone DDS, written from
// docs/protocol.md) is open_field's sheep 4 through herd run --external.
#include "external_run.hpp"

#include <gtest/gtest.h>

namespace herd::test {
namespace {

const std::string kSheep = HERD_CYCLONE_SHEEP;  // empty: not built

TEST(CycloneSheep, Sheep4OnCycloneDdsReachesTheGoalLikeAllHerd) {
  if (kSheep.empty()) GTEST_SKIP() << "cyclone_sheep was not built (cyclonedds-dev, cyclonedds-tools, libyaml-dev)";
  const std::string scenario = source("scenarios/open_field.yaml");
  const std::string all_herd = fresh_dir("cyclone-sheep-all-herd");
  const Result base_run = run_all_herd(scenario, 159, all_herd);
  ASSERT_EQ(base_run.exit_code, 0) << base_run.output;
  // Announcing itself every 20 ms, the Cyclone participant is found by the world at once.
  const ExternalRun r = run_external(scenario, "sheep-4", 159, {kSheep}, fresh_dir("cyclone-sheep"),
                                     {"CYCLONEDDS_URI=file://" + source("tests/interop/cyclonedds.xml")});
  ASSERT_FALSE(r.command.empty()) << r.herd.output;
  ASSERT_EQ(r.herd.exit_code, 0) << r.herd.output << "\nagent:\n" << r.agent_log;
  EXPECT_EQ(r.agent_exit, 0) << r.agent_log;
  const auto base = read_json(all_herd + "/summary.json"), ext = read_json(r.dir + "/summary.json");
  EXPECT_TRUE(ext.at("reached_goal").get<bool>());
  const double t0 = base.at("sim_time_s").get<double>(), t = ext.at("sim_time_s").get<double>();
  EXPECT_NEAR(t, t0, 0.005 * t0);
  // The same law in C, the same doubles: the all-herd trajectory byte for byte.
  EXPECT_EQ(read_file(r.dir + "/trajectory.csv"), read_file(all_herd + "/trajectory.csv"));
  EXPECT_EQ(read_json(r.dir + "/summary.json")["state_digest"], read_json(all_herd + "/summary.json")["state_digest"]);
  EXPECT_EQ(answered_ticks(r.dir, "sheep-4"), ext.at("ticks").get<int>() + 1);
  EXPECT_NE(r.agent_log.find("the world ended the run: goal reached"), std::string::npos) << r.agent_log;
}

}  // namespace
}  // namespace herd::test
