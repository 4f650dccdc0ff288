// The world's checkpoints: written every simulation.checkpoint_s, and a resumed world's restore.
#include "world_app.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace herd::world {

namespace {
std::int64_t unix_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

void WorldApp::restore(const Checkpoint& c) {
  engine_.world().restore(c.tick, c.positions, c.velocities);
  engine_.metrics().restore(c.metrics);
  engine_.restore(c.phase, c.waypoint, c.in_contact);
  engine_.restore_judgement(c.claims_refused, c.state_digest);
  ledger_.restore(c.ledger);
  windows_ = c.windows;
  deadline_.restore(c.deadline);
  resumed_ = {c.tick, c.resumes + 1, c.wall_s, c.ticking_s, c.startup_s};
  // The round trips measured so far are in latency.csv, which the recorder cut back to the
  // checkpoint; a checkpoint that carried them would grow with the run.
  latency_.restore(recount_latency((std::filesystem::path(options_.out_dir) / "latency.csv").string(),
                                   LatencyBook::kWarmupTicks),
                   c.ticks_overrun);
  // The summary of the world that died (or of herd run's failure) is not this run's end.
  std::filesystem::remove(std::filesystem::path(options_.out_dir) / "summary.json");
}

void WorldApp::note_resume(const Checkpoint& c) {
  const double ago_s = (unix_ms() - c.written_unix_ms) / 1e3;
  char line[400];
  if (recorder_.rows_cut() > 0)
    std::snprintf(line, sizeof line,
                  "resume: a new world goes on from the checkpoint of tick %llu (t=%.2f s, written %.1f s of wall "
                  "time ago); the world before reached t=%.2f s: its %llu rows after the checkpoint are computed "
                  "again (resume %d of this run)",
                  static_cast<unsigned long long>(c.tick), c.t, ago_s, recorder_.cut_until_t(),
                  static_cast<unsigned long long>(recorder_.rows_cut()), resumed_.resumes);
  else
    std::snprintf(line, sizeof line,
                  "resume: a new world goes on from the checkpoint of tick %llu (t=%.2f s, written %.1f s of wall "
                  "time ago); the world before wrote no row after it (resume %d of this run)",
                  static_cast<unsigned long long>(c.tick), c.t, ago_s, resumed_.resumes);
  recorder_.event(t(), line);
  spdlog::info("{}", line);
  // On the simulated clock the world was away from the checkpoint to where it had got.
  windows_.push_back({"crash", "world", c.t, std::max(c.t, recorder_.cut_until_t())});
}

void WorldApp::write_checkpoint() {
  const std::int64_t start = now_ns();
  Checkpoint c;
  c.scenario = scenario_.def.name;
  c.scenario_hash = scenario_hash_;
  c.run_id = run_id_;
  c.mode = to_string(options_.mode);
  c.tick = tick();
  c.t = t();
  c.positions = world().positions();
  c.velocities = world().velocities();
  c.phase = engine_.phase();
  c.waypoint = engine_.waypoint();
  c.claims_refused = engine_.claims_refused();
  c.state_digest = engine_.state_digest().value();
  c.metrics = engine_.metrics().state();
  c.ledger = ledger_.state();
  c.in_contact = engine_.in_contact();
  c.windows = windows_;
  c.deadline = deadline_.state();
  c.ticks_overrun = latency_.ticks_overrun();
  const RunRecorder::Offsets at = recorder_.offsets();
  c.trajectory_bytes = at.trajectory_bytes;
  c.latency_bytes = at.latency_bytes;
  c.rows = at.rows;
  const RunTimes now = times();
  c.wall_s = now.wall_s;
  c.ticking_s = now.ticking_s;
  c.startup_s = now.startup_s;
  c.written_unix_ms = unix_ms();
  c.resumes = resumed_.resumes;
  herd::write_checkpoint(checkpoint_path(options_.out_dir), c);
  checkpoint_us_.push_back((now_ns() - start) / 1e3);
}

}  // namespace herd::world
