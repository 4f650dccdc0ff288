// Fault plans (the `faults:` section of a scenario, or a file of its own): message faults per
// link, crashes with restarts, and partitions, all on the simulated clock, with one seed.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace herd {

/// How a link loses messages.
struct LossSpec {
  enum class Model { None, Bernoulli, GilbertElliott };
  Model model = Model::None;
  double p_loss = 0.0;       ///< Bernoulli: probability that a message is lost, [0, 1]
  double p = 0.0;            ///< Gilbert-Elliott: P(good -> bad) per message, [0, 1]
  double r = 1.0;            ///< Gilbert-Elliott: P(bad -> good) per message, [0, 1]
  double loss_in_bad = 1.0;  ///< Gilbert-Elliott: loss probability in the bad state, [0, 1]
  double loss_in_good = 0.0; ///< Gilbert-Elliott: loss probability in the good state, [0, 1]

  /// Long-run fraction of messages lost (Gilbert-Elliott: stationary mix of the two states).
  double mean_loss() const;
};

/// Which clock a link rule acts on. Wall: on the wire, in real milliseconds (the fault
/// transport). Simulated: in the world's own model of the network, in simulated milliseconds.
enum class LinkClock { Wall, Simulated };

/// Faults on the messages from `from` to `to` (process names, or "any").
struct LinkFault {
  std::string from = "any";
  std::string to = "any";
  LossSpec loss;
  double delay_ms = 0.0;   ///< added one-way delay, >= 0
  double jitter_ms = 0.0;  ///< delay varies uniformly in [delay - jitter, delay + jitter], <= delay
  LinkClock clock = LinkClock::Wall;

  bool matches(const std::string& sender, const std::string& receiver) const;
};

/// SIGKILL `process` at simulated time `at`; start it again `restart_after` seconds later.
struct CrashFault {
  std::string process;
  double at = 0.0;                     ///< simulated seconds, >= 0
  std::optional<double> restart_after; ///< seconds, > 0; nullopt: it stays dead
};

/// The named processes neither send nor receive anything in [from, to) (simulated seconds).
struct PartitionFault {
  std::vector<std::string> processes;
  double from = 0.0;
  double to = 0.0;
};

/// A fault window on the simulated clock: when a process was down or cut off (summary.json's
/// fault_windows, checkpoints, the world's state topic).
struct FaultWindow {
  std::string kind, process;     ///< kind: crash or partition
  double from = 0.0, to = -1.0;  ///< seconds; to < 0: still open
};

struct FaultPlan {
  std::uint64_t seed = 0;
  std::vector<LinkFault> links;
  std::vector<CrashFault> crashes;
  std::vector<PartitionFault> partitions;

  bool empty() const { return links.empty() && crashes.empty() && partitions.empty(); }
  /// The first link rule that matches (sender, receiver), or nullptr. Rules are tried in order.
  const LinkFault* link(const std::string& sender, const std::string& receiver) const;
  /// Whether `process` is cut off at simulated time t.
  bool partitioned(const std::string& process, double t) const;
};

/// Process names a plan may use: "world", "sheepdog", "sheep-1" .. "sheep-N".
std::vector<std::string> process_names(int sheep_count);

/// Parses a file whose top level holds one key, `faults:`. Unknown keys, unknown process names
/// (not in `processes`, nor "any" where a link allows it), probabilities outside [0, 1], negative
/// times or delays, jitter > delay, a partition with to <= from ... throw ScenarioError naming the
/// file and the field (e.g. "faults.links[1].loss.p").
FaultPlan parse_fault_file(const std::string& yaml_text, const std::string& source,
                           const std::vector<std::string>& processes);

/// The plan as YAML text with the top-level `faults:` key, which parse_fault_file reads back.
std::string to_yaml(const FaultPlan& plan);

}  // namespace herd
