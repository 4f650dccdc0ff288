// herd run --in-process: the whole method in this one process (herd::run_local), without DDS.
#pragma once

#include "herd/scenario.hpp"
#include "herd/sim_network.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace herd::cli {

/// Runs `scenario` to its end and writes the run directory a distributed run writes (plan.json,
/// trajectory.csv, events.log, summary.json), so that the two compare file by file: in lockstep
/// their trajectory.csv are the same bytes. Returns summary.json's content; a write that failed
/// (herd::WriteError) makes it exit_code 3 with the message in "failure" and "end_reason".
/// `plan`: its links in simulated time act as they do in the world (herd/sim_network.hpp).
nlohmann::json run_in_process(const Scenario& scenario, const std::filesystem::path& dir,
                              const FaultPlan* plan = nullptr, SimDelivery delivery = SimDelivery::Reliable);

}  // namespace herd::cli
