// World checkpoints: what one holds is enough to go on bit for bit, it reads back exactly, a bad
// or torn file gives one message naming it, and the run files are cut back to it.
#include "herd/checkpoint.hpp"
#include "herd/local_run.hpp"
#include "herd/run_recorder.hpp"
#include "herd/scenario.hpp"
#include "herd/sheep_controller.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace herd {
namespace {

namespace fs = std::filesystem;

Scenario open_field() { return load_scenario(std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml"); }

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("herd-checkpoint-" + std::to_string(getpid()) + "-" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// What the world would write at the start of `tick`: the state after the step of tick - 1.
Checkpoint snapshot(const WorldModel& w, const RunMetrics& m, const SheepdogStep& last) {
  Checkpoint c;
  c.scenario = w.scenario().def.name;
  c.scenario_hash = 42;
  c.run_id = "r1";
  c.mode = "lockstep";
  c.tick = w.tick();
  c.rows = w.tick();
  c.t = w.t();
  c.positions = w.positions();
  c.velocities = w.velocities();
  c.phase = last.phase;
  c.waypoint = last.waypoint;
  c.metrics = m.state();
  c.ledger.agents.assign(w.positions().size(), AgentRecord{});
  c.in_contact.assign(w.positions().size(), false);
  c.ledger.agents[2].missed = 3;
  c.ledger.pending = {{w.tick() - 1, 2}};
  c.windows = {{"crash", "sheep-3", 12.0, 16.0}, {"partition", "sheep-1", 30.0, -1.0}};
  c.deadline.window = {100.5, 0.1 + 0.2, 1e-300};
  c.deadline.added = 3;
  return c;
}

TEST(Checkpoint, GoesOnBitForBitFromTheMiddleOfARun) {
  const Scenario s = open_field();
  std::ostringstream whole;
  std::optional<Checkpoint> at;
  LocalRunHooks whole_run;
  whole_run.observer = [&](const WorldModel& w, const SheepdogStep& ds, const RunMetrics& m) {
    if (w.tick() == 2000) at = snapshot(w, m, ds);
  };
  const RunMetrics metrics_whole = *run_local(s, whole_run).metrics;
  ASSERT_TRUE(at) << "the run ended before t = 20 s";

  // Through the file and back, then on from there with fresh objects.
  const fs::path dir = temp_dir();
  write_checkpoint(checkpoint_path(dir.string()), *at);
  const Checkpoint c = read_checkpoint(checkpoint_path(dir.string()), int(s.formation.ids.size()) + 1);
  WorldModel world(s);
  world.restore(c.tick, c.positions, c.velocities);
  RunMetrics metrics(world);
  metrics.restore(c.metrics);
  SheepdogController dog(sheepdog_config(s), s.map);
  dog.restore(c.phase, c.waypoint);
  std::vector<SheepController> sheep;
  for (int id : s.formation.ids) sheep.emplace_back(s.formation, id, s.def.control, s.def.max_speed_of(id));
  Phase end = Phase::Positioning;
  while (world.tick() < 30000) {
    const SheepdogStep ds = dog.step(world.position(kSheepdogId), world.c_F(), world.t());
    if ((end = ds.phase) == Phase::Done || ds.phase == Phase::Stalled) break;
    for (const SheepController& sc : sheep) world.set_command(sc.id(), sc.command(world.observe_sheep(sc.id())));
    world.set_command(kSheepdogId, ds.v);
    metrics.add_contacts(world.step().contacts);
    metrics.record(world);
  }
  EXPECT_EQ(end, Phase::Done);

  // The uninterrupted run, to its end.
  WorldModel reference(s);
  LocalRunHooks reference_run;
  reference_run.on_tick_start = [&](const WorldModel& w, const SheepdogStep&) {
    reference.restore(w.tick(), w.positions(), w.velocities());
  };
  run_local(s, reference_run);
  EXPECT_EQ(world.tick(), reference.tick());
  for (std::size_t id = 0; id < world.positions().size(); ++id) {
    EXPECT_EQ(world.positions()[id].x(), reference.positions()[id].x()) << "agent " << id;
    EXPECT_EQ(world.positions()[id].y(), reference.positions()[id].y()) << "agent " << id;
  }
  EXPECT_EQ(metrics.max_distortion(), metrics_whole.max_distortion());
  EXPECT_EQ(metrics.mean_distortion(), metrics_whole.mean_distortion());
  EXPECT_EQ(metrics.cf_travel_m(), metrics_whole.cf_travel_m());
  EXPECT_EQ(metrics.dog_travel_m(), metrics_whole.dog_travel_m());
  EXPECT_EQ(metrics.min_clearance_m(), metrics_whole.min_clearance_m());
  EXPECT_EQ(metrics.contacts(), metrics_whole.contacts());
  fs::remove_all(dir);
}

TEST(Checkpoint, RoundTripIsExact) {
  const Scenario s = open_field();
  WorldModel w(s);
  w.set_command(1, Vec2(0.1, 1.0 / 3.0));
  w.step();
  RunMetrics m(w);
  Checkpoint c = snapshot(w, m, SheepdogStep{});
  c.metrics.min_sheep_distance = std::numeric_limits<double>::infinity();  // not taken yet
  c.phase = Phase::Pushing;
  c.waypoint = 3;
  const Checkpoint back = checkpoint_from_json(nlohmann::json::parse(to_json(c).dump()), "cp.json");
  EXPECT_EQ(to_json(back), to_json(c));
  EXPECT_EQ(back.velocities[1].y(), 1.0 / 3.0);
  EXPECT_EQ(back.deadline.window[1], 0.1 + 0.2);
  EXPECT_TRUE(std::isinf(back.metrics.min_sheep_distance));
  EXPECT_EQ(back.phase, Phase::Pushing);
  EXPECT_EQ(back.waypoint, 3u);
  ASSERT_EQ(back.windows.size(), 2u);
  EXPECT_EQ(back.windows[1].to, -1.0);
  EXPECT_EQ(back.ledger.pending, c.ledger.pending);
}

// The message of read_checkpoint for a file holding `text`.
std::string problem_of(const std::string& text, int agents = 0) {
  const fs::path dir = temp_dir();
  const std::string path = (dir / "checkpoint.json").string();
  std::ofstream(path) << text;
  try {
    read_checkpoint(path, agents);
  } catch (const ScenarioError& e) {
    fs::remove_all(dir);
    return e.what();
  }
  fs::remove_all(dir);
  return "(no error)";
}

TEST(CheckpointError, OneMessageNamingFileFieldAndProblem) {
  const Scenario s = open_field();
  WorldModel w(s);
  const std::string good = to_json(snapshot(w, RunMetrics(w), SheepdogStep{})).dump();
  EXPECT_NE(problem_of(good.substr(0, good.size() / 2)).find("checkpoint.json: (json): not valid JSON: the file is torn"),
            std::string::npos);
  EXPECT_NE(problem_of("[]").find("the top level is not an object"), std::string::npos);
  auto edited = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = nlohmann::json::parse(good);
    edit(j);
    return problem_of(j.dump(), 5);
  };
  EXPECT_NE(edited([](auto& j) { j["format"] = "x"; }).find("format: must be \"herd world checkpoint\""), std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["version"] = 9; }).find("version: version 9 is not this herd's (2)"), std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["state_digest"] = "12"; }).find("state_digest: must be 16 lower-case hex digits"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["agents"][0].erase("claims_refused"); }).find("agents[0].claims_refused: missing"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["metrics"].erase("samples"); }).find("metrics.samples: missing"), std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["tick"] = -3; }).find("tick: must be a whole number >= 0"), std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["sheepdog"]["phase"] = "herding"; }).find("sheepdog.phase: unknown phase 'herding'"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["positions"][1] = {1.0}; }).find("positions[1]: must be [x, y]"), std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["positions"].erase(4); }).find("positions: 4 bodies where the scenario has 5"),
            std::string::npos);
  EXPECT_EQ(edited([](auto&) {}), "(no error)");
  const fs::path dir = temp_dir();
  try {
    read_checkpoint((dir / "checkpoint.json").string());
    ADD_FAILURE() << "a missing checkpoint was read";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "(file)");
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Checkpoint, WrittenAtomicallyOverTheOldOne) {
  const Scenario s = open_field();
  WorldModel w(s);
  const fs::path dir = temp_dir();
  Checkpoint c = snapshot(w, RunMetrics(w), SheepdogStep{});
  write_checkpoint(checkpoint_path(dir.string()), c);
  c.tick = c.rows = 100;
  write_checkpoint(checkpoint_path(dir.string()), c);
  EXPECT_EQ(read_checkpoint(checkpoint_path(dir.string())).tick, 100u);
  EXPECT_FALSE(fs::exists(checkpoint_path(dir.string()) + ".tmp"));
  fs::remove_all(dir);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RunRecorderResume, CutsTheFilesBackToTheCheckpoint) {
  const Scenario s = open_field();
  const fs::path dir = temp_dir();
  WorldModel w(s);
  RunRecorder::Offsets at;
  std::string trajectory_at;
  {
    RunRecorder r(dir.string(), s);
    for (int k = 0; k < 3; ++k) {
      r.row(w, Phase::Positioning, 1);
      r.latency(w.tick(), "sheep-1", 10.0, 1.0, "ok");
      w.set_command(1, Vec2(1.0, 0.0));
      w.step();
    }
    at = r.offsets();
    EXPECT_EQ(at.rows, 3u);
    trajectory_at = text_of(dir / "trajectory.csv");
    for (int k = 0; k < 2; ++k) {
      r.row(w, Phase::Pushing, 2);
      r.latency(w.tick(), "sheep-1", 10.0, 1.0, "ok");
      w.step();
    }
    r.event(0.04, "before the crash");
    r.flush();
  }
  std::ofstream(dir / "trajectory.csv", std::ios::app) << "0.0500,1.2";  // torn by the kill
  {
    RunRecorder r(dir.string(), at);
    EXPECT_EQ(r.rows_cut(), 2u);
    EXPECT_DOUBLE_EQ(r.cut_until_t(), 0.04);
    EXPECT_EQ(text_of(dir / "trajectory.csv"), trajectory_at);
    EXPECT_EQ(r.offsets().trajectory_bytes, at.trajectory_bytes);
    r.event(0.03, "resumed");
  }
  const std::string latency = text_of(dir / "latency.csv");
  EXPECT_EQ(std::count(latency.begin(), latency.end(), '\n'), 4);  // header + 3
  EXPECT_NE(text_of(dir / "events.log").find("before the crash\nt=0.03 resumed\n"), std::string::npos);

  at.trajectory_bytes += 1'000'000;
  try {
    RunRecorder r(dir.string(), at);
    ADD_FAILURE() << "resumed from files shorter than the checkpoint";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv: (size)"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace herd
