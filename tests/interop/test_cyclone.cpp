// A second DDS vendor on herd's wire: Eclipse Cyclone DDS (cyclone_tap) reads real herd runs, and
// what it received is checked against the world's own outputs.
#include "harness.hpp"
#include "sensing_check.hpp"

#include "herd/dds/topics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>

namespace herd::test {
namespace {

const std::string kTap = HERD_CYCLONE_TAP;  // empty: not built, HERD_CYCLONE_MISSING says why

#define SKIP_WITHOUT_CYCLONE() \
  if (kTap.empty()) GTEST_SKIP() << HERD_CYCLONE_MISSING << ": the interop tests need it (scripts/install-deps.sh)"

// The roles of scenarios/open_field.yaml (`herd check`): a 3-coleader formation.
const std::map<int, std::set<int>> kColeaders{{1, {2}}, {2, {3}}, {3, {1}}};
const int kFollower = 4;
const std::set<int> kFollowerNeighbours{1, 3};
const int kSheep = 4;

using Lines = std::map<std::string, std::vector<nlohmann::json>>;

/// The tap's JSON lines, by topic.
Lines read_lines(const std::string& path) {
  Lines by_topic;
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    by_topic[j.at("topic").get<std::string>()].push_back(std::move(j));
  }
  return by_topic;
}

XY xy(const nlohmann::json& a) { return {a.at(0).get<double>(), a.at(1).get<double>()}; }

Seen to_seen(const nlohmann::json& j) {
  Seen s{j.at("tick").get<std::uint64_t>(), j.at("sees_sheepdog").get<bool>(), xy(j.at("sheepdog")), xy(j.at("c_F")), {}};
  for (const auto& n : j.at("neighbours")) s.neighbours.insert(n.at("id").get<int>());
  return s;
}

struct TapRun {
  Result herd;          // herd run's exit status and output
  int tap_exit = -1;
  std::string tap_log;
  std::string run_dir;
  Lines lines;                       // what the tap received
  std::vector<TrajectoryRow> rows;   // the world's trajectory.csv
  double two_R_F = 0;                // from the world's summary.json
};

/// Starts cyclone_tap on `domain`, then `herd run scenarios/open_field.yaml` there (lockstep).
/// No --udp: Fast DDS's default participant offers UDP beside its shared memory, and Cyclone DDS
/// (which has no Fast DDS shared memory) is reached over UDP.
TapRun run_with_tap(const std::string& name, int domain, const std::string& qos) {
  TapRun t;
  const std::string dir = fresh_dir(name);
  const std::string out = dir + "/cyclone.jsonl", log = dir + "/tap.log", d = std::to_string(domain);
  t.run_dir = dir + "/run";
  // tests/interop/cyclonedds.xml: Cyclone announces itself every 20 ms, so that the world (still
  // creating its entities when the tap first answers it) learns of the tap before tick 0.
  setenv("CYCLONEDDS_URI", ("file://" + source("tests/interop/cyclonedds.xml")).c_str(), 1);
  const pid_t tap = spawn({kTap, "--domain", d, "--sheep", std::to_string(kSheep), "--out", out, "--qos", qos,
                           "--timeout", "240"},
                          log);
  unsetenv("CYCLONEDDS_URI");
  if (!wait_for_text(log, "ready:", 30)) {
    wait_for(tap, 0);
    t.tap_log = read_file(log);
    return t;
  }
  t.herd = run({bin("herd"), "run", "--transport", "udp", source("scenarios/open_field.yaml"), "--out", t.run_dir, "--domain", d, "--qos",
                qos, "--no-plot"});
  t.tap_exit = wait_for(tap, 30);
  t.tap_log = read_file(log);
  if (t.tap_exit == 0) t.lines = read_lines(out);
  if (t.herd.exit_code == 0) {
    t.rows = read_trajectory(t.run_dir + "/trajectory.csv");
    t.two_R_F = 2.0 * read_json(t.run_dir + "/summary.json").at("R_F").get<double>();
  }
  return t;
}

/// Both ran to the end, and the durable topics arrived: the scenario text as the file has it,
/// the end with the world's exit status.
void expect_scenario_and_end(const TapRun& t) {
  ASSERT_EQ(t.herd.exit_code, 0) << t.herd.output << "\ncyclone_tap:\n" << t.tap_log;
  ASSERT_EQ(t.tap_exit, 0) << t.tap_log;
  ASSERT_GT(t.rows.size(), 1000u);
  const auto& scenario = t.lines.count(dds::kScenarioTopic) ? t.lines.at(dds::kScenarioTopic) : std::vector<nlohmann::json>{};
  const auto& control = t.lines.count(dds::kControlTopic) ? t.lines.at(dds::kControlTopic) : std::vector<nlohmann::json>{};
  ASSERT_FALSE(scenario.empty()) << "no sample on " << dds::kScenarioTopic;
  // The run's state, newest only: a tap that joins late sees fewer of waiting, ticking, ended
  // (and the world's second ended, once every reader acknowledged the first, when the tap takes
  // both in one batch).
  ASSERT_FALSE(control.empty()) << "no run state on " << dds::kControlTopic;
  ASSERT_LE(control.size(), 4u);
  const std::string run_id = scenario.front().at("run_id");
  const std::string text = read_file(source("scenarios/open_field.yaml"));
  for (const auto& s : scenario) {  // the world re-announces every second: all of the same run
    EXPECT_EQ(s.at("run_id"), run_id);
    EXPECT_EQ(s.at("yaml").get<std::string>(), text);
  }
  const nlohmann::json summary = read_json(t.run_dir + "/summary.json");
  const nlohmann::json& end = control.back();
  EXPECT_EQ(end.at("run_id"), run_id);
  EXPECT_EQ(end.at("state"), "ended");
  EXPECT_EQ(scenario.front().at("protocol_version").get<int>(), 2);
  EXPECT_EQ(end.at("exit_code").get<int>(), t.herd.exit_code);
  EXPECT_EQ(end.at("exit_code").get<int>(), summary.at("exit_code").get<int>());
  EXPECT_EQ(end.at("reason"), summary.at("end_reason"));
}

/// One agent's observations: of this run, no tick twice, the payload equal to the world's state
/// (positions decoded by another vendor's generated code); returns how many ticks arrived.
std::size_t expect_observations(const TapRun& t, int id) {
  const std::vector<TrajectoryRow>& rows = t.rows;
  const std::string topic = dds::observation_topic(id);
  const std::string run_id = t.lines.at(dds::kScenarioTopic).front().at("run_id");
  std::vector<int> arrived(rows.size(), 0);
  auto it = t.lines.find(topic);
  if (it == t.lines.end()) return 0;
  for (const auto& o : it->second) {
    const auto tick = o.at("tick").get<std::uint64_t>();
    if (o.at("run_id") != run_id || tick >= rows.size() || arrived[tick]++) {
      ADD_FAILURE() << topic << ": tick " << tick << " of run " << o.at("run_id") << " is foreign or repeated";
      return 0;
    }
    const TrajectoryRow& row = rows[tick];
    const XY expected_self = id == 0 ? row.sheepdog : row.sheep.at(id - 1);
    if (!matches_csv(xy(o.at("self")), expected_self)) {
      ADD_FAILURE() << topic << ": self at tick " << tick << " is not the world's " << o.at("self");
      return 0;
    }
    if (id == 0) {  // the sheepdog sees everything
      bool all = o.at("sees_sheepdog").get<bool>() && matches_csv(xy(o.at("c_F")), row.c_F) &&
                 o.at("neighbours").size() == row.sheep.size();
      for (const auto& n : o.at("neighbours"))
        all = all && matches_csv(xy(n.at("position")), row.sheep.at(n.at("id").get<int>() - 1));
      if (!all) {
        ADD_FAILURE() << topic << ": tick " << tick << " is not the world's state: " << o.dump();
        return 0;
      }
    }
  }
  return std::count(arrived.begin(), arrived.end(), 1);
}

/// The first tick of one agent's observations that the tap received (the row count if none).
std::size_t first_tick_seen(const TapRun& t, int id) {
  std::size_t first = t.rows.size();
  if (auto it = t.lines.find(dds::observation_topic(id)); it != t.lines.end())
    for (const auto& o : it->second) first = std::min<std::size_t>(first, o.at("tick").get<std::uint64_t>());
  return first;
}

std::vector<Seen> seen_by(const TapRun& t, int id) {
  std::vector<Seen> seen;
  auto it = t.lines.find(dds::observation_topic(id));
  if (it != t.lines.end())
    for (const auto& o : it->second) seen.push_back(to_seen(o));
  return seen;
}

/// The sensing rule of MODEL.md section 3 on what Cyclone DDS received (the check test_sensing does on Fast DDS).
void expect_sensing_rule(const TapRun& t) {
  expect_follower(dds::agent_name(kFollower), seen_by(t, kFollower), kFollowerNeighbours);
  for (const auto& [id, neighbours] : kColeaders) {
    const SensingCounts c = expect_coleader(dds::agent_name(id), seen_by(t, id), neighbours, t.rows, t.two_R_F);
    EXPECT_GT(c.inside, 100) << dds::agent_name(id);  // the rule was exercised both ways
    EXPECT_GT(c.outside, 100) << dds::agent_name(id);
  }
}

TEST(CycloneDDS, AcceptsEveryTopicNameTheProjectMakes) {
  SKIP_WITHOUT_CYCLONE();
  const std::string dir = fresh_dir("interop-names");
  const auto names = dds::all_topics(100);
  std::string text;
  for (const std::string& n : names) text += n + "\n";
  write_file(dir + "/names.txt", text);
  const Result r = run({kTap, "--domain", "100", "--check-names", dir + "/names.txt"}, 60);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string n = std::to_string(names.size());
  EXPECT_NE(r.output.find(n + " names, " + n + " accepted, 0 refused"), std::string::npos) << r.output;
}

// The check above can fail: Cyclone DDS refuses the names herd used before (issue 8).
TEST(CycloneDDS, RefusesATopicNameWithADash) {
  SKIP_WITHOUT_CYCLONE();
  const std::string dir = fresh_dir("interop-dash");
  write_file(dir + "/names.txt", "herd/obs/sheep_1\nherd/obs/sheep-1\n");
  const Result r = run({kTap, "--domain", "101", "--check-names", dir + "/names.txt"}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("line 2: topic name 'herd/obs/sheep-1' refused"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 names, 1 accepted, 1 refused"), std::string::npos) << r.output;
}

TEST(CycloneDDS, ReadsEveryTickOfAnOpenFieldRunAndTheSensingRuleHolds) {
  SKIP_WITHOUT_CYCLONE();
  const TapRun t = run_with_tap("interop-reliable", 102, "reliable");
  expect_scenario_and_end(t);
  if (HasFatalFailure()) return;
  // Reliable readers: every tick's observation from the first one on, to every agent. The world
  // does not wait for a tap, which is no agent: now and then its writers learn of the tap's
  // readers a few ticks after tick 0 (13 ticks, 10 ms, once in a full suite), however fast it announces.
  for (int id = 0; id <= kSheep; ++id) {
    const std::size_t first = first_tick_seen(t, id);
    EXPECT_LE(first, 200u) << dds::observation_topic(id) << ": matched late\n" << t.tap_log;
    EXPECT_EQ(expect_observations(t, id), t.rows.size() - first)
        << dds::observation_topic(id) << ": ticks missing after tick " << first
        << "; the tap's matches (steady clock, as world_sent_ns):\n"
        << t.tap_log;
  }
  expect_sensing_rule(t);
}

// herd's best_effort QoS set: a best-effort Cyclone reader matches the best-effort writers.
TEST(CycloneDDS, ReadsABestEffortRun) {
  SKIP_WITHOUT_CYCLONE();
  const TapRun t = run_with_tap("interop-best-effort", 103, "best_effort");
  expect_scenario_and_end(t);
  if (HasFatalFailure()) return;
  for (int id = 0; id <= kSheep; ++id)  // best effort: nearly all (loopback rarely drops)
    EXPECT_GT(expect_observations(t, id), t.rows.size() * 9 / 10) << dds::observation_topic(id);
  expect_sensing_rule(t);
}

}  // namespace
}  // namespace herd::test
