// `herd sweep SPEC.yaml --out DIR`: runs `herd run` once per cell of a grid of
// scenario x loss x QoS x seed, each on its own DDS domain with its own fault plan, collects every
// run's summary.json into DIR/results.csv and draws the comparison with plot_sweep.py.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace herd::cli {

struct SweepOptions {
  std::string spec;       ///< the sweep's YAML file
  std::string out_dir;    ///< DIR: results.csv, table.md, the plots, runs/<cell>/
  int domain_base = 100;  ///< the first domain: a cell takes the lowest one from here no running cell holds
  int jobs = 0;           ///< runs at a time; 0: default_sweep_jobs()
};

/// A parsed sweep specification. Scenario paths are resolved (the current directory first, then
/// the spec file's directory, then its parent) and every scenario has been validated.
struct SweepSpec {
  std::string name;
  std::vector<std::string> scenarios;       ///< resolved paths
  std::vector<std::string> scenario_names;  ///< each scenario's `name:`
  std::vector<double> loss;                 ///< Bernoulli loss per message, [0, 1]
  std::vector<std::string> qos;             ///< reliable | best_effort
  std::vector<std::uint64_t> seeds;
  std::string link_from = "any";
  std::string link_to = "any";
  std::optional<double> max_time;           ///< accepted, not passed on (herd run has no flag)
};

/// Runs at a time by default: two per core. A run's processes spend most of a lossy run waiting
/// for deadlines and heartbeats, so one per core leaves the machine half idle.
int default_sweep_jobs();

/// Reads and checks a spec file. Throws herd::ScenarioError ("FILE: FIELD: problem").
SweepSpec load_sweep_spec(const std::string& path);

/// The fault file of one cell: Bernoulli `loss` on the spec's link (no link at all for loss 0).
std::string sweep_fault_yaml(const SweepSpec& spec, double loss, std::uint64_t seed);

/// Exit status: 0 every run ended with 0 or 1; 2 bad spec or options; 3 a run failed (2 or 3),
/// could not start, or the sweep was stopped by a signal.
int sweep(const SweepOptions& options);

}  // namespace herd::cli
