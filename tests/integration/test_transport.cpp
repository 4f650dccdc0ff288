// --transport auto, the default: shared memory for a small run on one host without a fault plan,
// UDP under a plan that loses messages. Read from what the world wrote, not what herd printed.
#include "harness.hpp"

#include <gtest/gtest.h>

namespace herd::test {
namespace {

TEST(Transport, AutoTakesSharedMemoryForOpenField) {
  const std::string dir = fresh_dir("transport_auto_shm");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain", "165",
                        "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(dir + "/summary.json")["transport"], "shm");
  EXPECT_NE(r.output.find("transport: shm (auto: 4 < 16 sheep"), std::string::npos) << r.output;
}

TEST(Transport, AutoTakesUdpUnderALossPlan) {
  const std::string dir = fresh_dir("transport_auto_udp");
  write_file(dir + "/loss.yaml", "faults:\n  seed: 3\n  links:\n    - {from: any, to: any, loss: 0.05}\n");
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir + "/run", "--domain",
                        "166", "--faults", dir + "/loss.yaml", "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(dir + "/run/summary.json")["transport"], "udp+faults");
  EXPECT_NE(read_file(dir + "/run/events.log").find("transport udp"), std::string::npos);
}

}  // namespace
}  // namespace herd::test
