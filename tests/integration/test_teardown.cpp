// The end of a run over DDS: the world leaves the domain first and every agent after it, so that
// the world removes no participant at the end (dozens removed back to back abort Fast DDS 2.9.1's
// world in a race of lease timers and removals, PDP.cpp:1140).
#include "harness.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace herd::test {
namespace {

namespace fs = std::filesystem;

// The first line of `text` that contains `what`; empty when none does.
std::string line_with(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find(what) != std::string::npos) return line;
  return "";
}

// "[19:22:11.730] [world] ..." as seconds of the day; -1 for a line without that stamp.
double stamp_of(const std::string& line) {
  int h = 0, m = 0;
  double s = 0.0;
  return std::sscanf(line.c_str(), "[%d:%d:%lf]", &h, &m, &s) == 3 ? h * 3600.0 + m * 60.0 + s : -1.0;
}

struct Case {
  const char* discovery;
  int domain;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.discovery; }

class Teardown : public ::testing::TestWithParam<Case> {};

TEST_P(Teardown, TheWorldLeavesBeforeEveryAgent) {
  const Case c = GetParam();
  const std::string dir = fresh_dir(std::string("teardown_") + c.discovery);
  const Result r = run({bin("herd"), "run", source("scenarios/open_field.yaml"), "--out", dir, "--domain",
                        std::to_string(c.domain), "--discovery", c.discovery, "--transport", "udp",
                        "--no-plot"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double end = stamp_of(line_with(r.output, "[world] [info] end: "));
  ASSERT_GE(end, 0.0) << r.output;
  // No agent had left when the world closed: its Fast DDS removed none of them.
  const std::string world = line_with(r.output, "[world] [info] left the domain");
  ASSERT_FALSE(world.empty()) << r.output;
  EXPECT_NE(world.find("0 during the run, 0 while the world closed"), std::string::npos) << world;
  int agents = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir + "/logs")) {
    const std::string log = read_file(e.path().string());
    // Each agent heard its world's participant leave, and only then closed its own.
    const std::string left = line_with(log, "the world's participant left");
    EXPECT_FALSE(left.empty()) << e.path() << ":\n" << log;
    EXPECT_GE(stamp_of(left), end) << e.path() << ": " << left;
    ++agents;
  }
  EXPECT_EQ(agents, 5) << "4 sheep and the sheepdog";
}

INSTANTIATE_TEST_SUITE_P(Discovery, Teardown, ::testing::Values(Case{"star", 75}, Case{"simple", 76}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.discovery); });

}  // namespace
}  // namespace herd::test
