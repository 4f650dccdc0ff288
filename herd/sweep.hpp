// `herd sweep SPEC.yaml --out DIR`: runs one experiment per cell of a grid over scenarios, message
// faults (loss, loss model, delay, jitter, clock), QoS, mode, strategy, max_time, scenario values
// by key path and seeds, collects every run's summary.json into DIR/results.csv and draws the
// comparison with plot_sweep.py.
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

/// A scenario value swept by its key path (`sheepdog.speed`): each value as YAML text.
struct SweepOverride {
  std::string key;
  std::vector<std::string> values;
};

/// A parsed sweep specification. Scenario paths are resolved (the current directory first, then
/// the spec file's directory, then its parent) and every scenario has been validated, with every
/// swept value applied to it.
struct SweepSpec {
  std::string name;
  std::vector<std::string> scenarios;       ///< resolved paths
  std::vector<std::string> scenario_names;  ///< each scenario's `name:`
  std::vector<std::string> scenario_modes;  ///< each scenario's simulation.mode
  std::vector<std::string> scenario_strategies;  ///< each scenario's sheepdog.strategy
  std::vector<double> scenario_max_times;   ///< each scenario's simulation.max_time
  std::vector<double> loss{0.0};            ///< mean loss per message, [0, 1]
  std::vector<std::string> loss_model{"bernoulli"};  ///< bernoulli | gilbert_elliott
  double burst_length = 4.0;                ///< gilbert_elliott: mean messages lost in a row
  std::vector<double> delay_ms{0.0};
  std::vector<double> jitter_ms{0.0};
  std::vector<std::string> clock;           ///< wall | simulated; empty: no clock key (wall)
  std::vector<std::string> qos{"reliable"};  ///< reliable | reliable_large | best_effort
  std::vector<std::string> mode;            ///< lockstep | realtime; empty: each scenario's
  std::vector<std::string> strategy;        ///< sheepdog strategies; empty: each scenario's
  std::vector<double> max_time;             ///< simulated seconds; empty: each scenario's
  std::vector<SweepOverride> overrides;     ///< in the spec's order
  std::vector<std::uint64_t> seeds{1};
  std::string link_from = "any";
  std::string link_to = "any";
  std::string processes = "auto";           ///< auto: in-process where the cell allows; always
};

/// One run of the grid: a value of every axis.
struct SweepCell {
  std::size_t index = 0;
  std::size_t scenario = 0;  ///< index into SweepSpec::scenarios
  double loss = 0.0;
  std::string loss_model = "bernoulli";
  double delay_ms = 0.0, jitter_ms = 0.0;
  std::string clock;                   ///< "" : not given (wall)
  std::string qos, mode, strategy;     ///< mode, strategy: "" the scenario's
  std::optional<double> max_time;      ///< nullopt: the scenario's
  std::vector<std::string> overrides;  ///< one value per SweepSpec::overrides
  std::uint64_t seed = 0;
  std::string name;                    ///< <scenario>-loss<L>-<qos>[-<other axes>]-s<seed>
};

/// Runs at a time by default: two per core. A run's processes spend most of a lossy run waiting
/// for deadlines and heartbeats, so one per core leaves the machine half idle.
int default_sweep_jobs();

/// Reads and checks a spec file. Throws herd::ScenarioError ("FILE: FIELD: problem").
SweepSpec load_sweep_spec(const std::string& path);

/// Every cell of the grid, in the order scenario, loss, loss model, delay, jitter, clock, qos,
/// mode, strategy, max_time, overrides, seed (the last varies fastest).
std::vector<SweepCell> sweep_cells(const SweepSpec& spec);

/// True when the cell has no message fault on any link.
bool sweep_cell_fault_free(const SweepCell& cell);

/// The cell runs inside herd itself (`herd run --in-process`): lockstep, no message fault or only
/// faults in simulated time, and the spec does not ask for processes.
bool sweep_cell_in_process(const SweepSpec& spec, const SweepCell& cell);

/// The fault file of one cell: its loss, delay and jitter on the spec's link (no link when fault-free).
std::string sweep_fault_yaml(const SweepSpec& spec, const SweepCell& cell);

/// The cell's scenario text: the scenario file with max_time and the overrides applied, or
/// nullopt when the cell changes no scenario value (the file is then run as it is).
std::optional<std::string> sweep_cell_scenario(const SweepSpec& spec, const SweepCell& cell);

/// The cell's value of every axis, in sweep_axis_columns() order: the effective value where the
/// spec sweeps none (the scenario's mode, strategy, max_time).
std::vector<std::string> sweep_axis_values(const SweepSpec& spec, const SweepCell& cell);

/// results.csv's axis columns beyond scenario, loss, qos, seed: delay_ms, jitter_ms, loss_model,
/// clock, mode, strategy, max_time, then one per override key.
std::vector<std::string> sweep_axis_columns(const SweepSpec& spec);

/// Exit status: 0 every run ended with 0 or 1; 2 bad spec or options; 3 a run failed (2 or 3),
/// could not start, or the sweep was stopped by a signal.
int sweep(const SweepOptions& options);

}  // namespace herd::cli
