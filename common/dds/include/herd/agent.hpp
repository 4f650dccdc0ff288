// The C++ SDK: a sheep is one function from observation to velocity, a sheepdog one strategy
// class; run_sheep / run_sheepdog do the rest (flags, joining the run, DDS) as herd's own do.
#pragma once

#include "herd/scenario.hpp"
#include "herd/sheep_law.hpp"
#include "herd/strategy_registry.hpp"

#include <functional>
#include <vector>

namespace herd {

/// An out-edge of this sheep in the desired shape: keep distance d_ij (metres) to sheep `to`.
struct SheepTarget {
  int to = 0;
  double d = 0.0;
};

/// What a sheep knows besides its observation, from the scenario the world announced.
struct SheepContext {
  int id = 0;
  Role role = Role::Leader;
  std::vector<SheepTarget> targets;  ///< out-edges, in the scenario's order (0, 1 or 2)
  /// An ordinary follower: +1 when it sits left of the directed line targets[0] -> targets[1]
  /// in the desired shape, -1 right (follower_target's `side`); else +1.
  int side = 1;
  ControlParams params;  ///< the scenario's control: section
  double v_max = 0.0;    ///< this sheep's top speed, m/s
  const Scenario* scenario = nullptr;  ///< the whole scenario, for laws that want more
};

/// One control step: the velocity command (m/s) for this observation. Runs on a DDS thread,
/// once per tick; a NaN or infinite component is a protocol error the world reports.
using SheepFn = std::function<Vec2(const SheepObservation& observation, const SheepContext& context)>;

/// The context of sheep `id` of `scenario`. Throws ScenarioError when it has no such sheep.
SheepContext sheep_context(const Scenario& scenario, int id);

/// A sheep process: parses herd-sheep's flags (--id, --domain, --run-id, --wait, --log-level,
/// --qos, --transport, --keys, ...), joins the run, answers every observation with `law`, and
/// returns the exit status for main (0 the run ended, 2 bad input, 3 runtime failure). An empty
/// `law`: the law the scenario names in herd's registry (what herd-sheep runs).
int run_sheep(int argc, char** argv, SheepFn law, const std::string& program = "herd-sheep");

/// A sheepdog process, with herd-sheepdog's flags: `factory` makes the strategy once the
/// scenario is known (an empty one: the strategy the scenario names in herd's registry).
int run_sheepdog(int argc, char** argv, SheepdogStrategyFactory factory = {},
                 const std::string& program = "herd-sheepdog");

}  // namespace herd

#ifdef HERD_INSTALLED_PROFILES
namespace herd::dds {
void set_installed_profiles(const std::string& path);
}  // namespace herd::dds
namespace herd::detail {
// An agent built with find_package(herd), wherever it is installed, finds the package's QoS
// profiles with no environment variable: the package names the file to the compiler.
inline const bool kInstalledProfiles = (dds::set_installed_profiles(HERD_INSTALLED_PROFILES), true);
}  // namespace herd::detail
#endif
