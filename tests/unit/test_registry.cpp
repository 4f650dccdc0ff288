// Laws compiled into herd register by name, and the in-process run takes the one the scenario
// names: a law registered here (sheep that never move) is the one run_local drives.
#include "herd/local_run.hpp"
#include "herd/strategy_registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace herd {
namespace {

class StillSheep : public SheepLaw {
 public:
  StillSheep(int id, Role role) : id_(id), role_(role) {}
  Vec2 command(const SheepObservation&) const override { return Vec2::Zero(); }
  int id() const override { return id_; }
  Role role() const override { return role_; }

 private:
  int id_;
  Role role_;
};

std::string open_field_with_law(const std::string& law) {
  std::ifstream in(std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string edges = "  edges: [[1, 2]";
  s.insert(s.find(edges), "  law: " + law + "\n");
  return s;
}

TEST(Registry, TheInProcessRunDrivesTheSheepLawTheScenarioNames) {
  register_sheep_law("test_still", [](const Formation& f, int id, const ControlParams&, double) {
    return std::make_unique<StillSheep>(id, f.role_of(id));
  });
  const auto names = sheep_law_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "test_still"), names.end());
  const Scenario still = build_scenario(parse_scenario(open_field_with_law("test_still"), "still.yaml"));
  const Scenario paper = build_scenario(parse_scenario(open_field_with_law("paper"), "paper.yaml"));
  const LocalRunResult r_still = run_local(still), r_paper = run_local(paper);
  EXPECT_FALSE(r_still.reached_goal);
  EXPECT_TRUE(r_paper.reached_goal);
  // Sheep that never move keep c_F where it began; the paper's law carries it to the goal.
  EXPECT_LT(r_still.metrics->cf_travel_m(), 0.01);
  EXPECT_GT(r_paper.metrics->cf_travel_m(), 10.0);
  EXPECT_THROW(build_scenario(parse_scenario(open_field_with_law("no_such_law"), "x.yaml")), ScenarioError);
}

}  // namespace
}  // namespace herd
