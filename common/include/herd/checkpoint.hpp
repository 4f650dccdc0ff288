// A world checkpoint: everything a run needs to go on from a tick after its world died, written
// atomically into the run directory and read back strictly (one message naming file and field).
#pragma once

#include "herd/command_ledger.hpp"
#include "herd/deadline.hpp"
#include "herd/fault_plan.hpp"
#include "herd/geometry.hpp"
#include "herd/metrics.hpp"
#include "herd/sheepdog_controller.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace herd {

struct Checkpoint {
  static constexpr int kVersion = 2;  // 2: claims_refused and state_digest
  std::string scenario;                   ///< the scenario's name
  std::uint64_t scenario_hash = 0;        ///< of its text: a checkpoint of another scenario is refused
  std::string run_id;
  std::string mode;                       ///< lockstep or realtime
  std::uint64_t tick = 0;                 ///< the next tick to run: rows 0..tick-1 are written
  double t = 0.0;                         ///< tick * dt, seconds (for people and messages)
  std::vector<Vec2> positions;            ///< by agent id, 0 = sheepdog, metres
  std::vector<Vec2> velocities;           ///< the command each body moves with (held on a miss)
  Phase phase = Phase::Positioning;       ///< the sheepdog's, as the world last heard it
  std::size_t waypoint = 1;
  std::vector<std::uint64_t> claims_refused;  ///< by agent id: DONE claims the world refused
  std::uint64_t state_digest = 0;         ///< of rows 0..tick-1 (herd/state_digest.hpp)
  RunMetrics::State metrics;
  LedgerState ledger;                     ///< the world's command ledger
  std::vector<bool> in_contact;           ///< by agent id: its step was refused at the last tick
  std::vector<FaultWindow> windows;
  AdaptiveDeadline::State deadline;
  std::uint64_t ticks_overrun = 0;        ///< realtime
  // Where the outputs stood: a resumed world cuts them back to here, so no row is lost or doubled.
  std::uint64_t trajectory_bytes = 0, latency_bytes = 0, rows = 0;
  double wall_s = 0.0;                    ///< wall time of the run so far (every world before)
  double ticking_s = 0.0;                 ///< of it, ticking (for the real-time factor)
  double startup_s = 0.0;                 ///< the first world's startup
  std::int64_t written_unix_ms = 0;       ///< when it was written, wall clock
  int resumes = 0;                        ///< worlds resumed before this one
};

nlohmann::json to_json(const Checkpoint& c);
/// Throws ScenarioError(source, FIELD, problem) for a missing or mistyped field, a wrong format
/// or version, or bodies that do not fit `agents` (when > 0).
Checkpoint checkpoint_from_json(const nlohmann::json& j, const std::string& source, int agents = 0);

/// Writes `path` through a temporary file and a rename: a reader finds the old checkpoint or
/// the new one, never half of one. Throws WriteError naming the file.
void write_checkpoint(const std::string& path, const Checkpoint& c);
/// Reads `path`. Throws ScenarioError(path, FIELD, problem): missing file, torn or invalid JSON,
/// or any problem of checkpoint_from_json.
Checkpoint read_checkpoint(const std::string& path, int agents = 0);

/// RUN_DIR/checkpoint.json.
std::string checkpoint_path(const std::string& run_dir);

/// The round trips a world measured before it died, recounted from its latency.csv (cut back to
/// the checkpoint) for the percentiles of summary.json: every ok or late row from tick `warmup`
/// on, and per tick the largest ok round trip (the world's own per-tick figure is not in the
/// file; this is within a few microseconds of it). Rows that do not parse are skipped.
struct LatencySamples {
  std::vector<double> rtt_us, agent_us, tick_rtt_us;
};
LatencySamples recount_latency(const std::string& latency_csv, std::uint64_t warmup);

/// FNV-1a of a text (the scenario's), for Checkpoint::scenario_hash.
std::uint64_t text_hash(const std::string& text);

}  // namespace herd
