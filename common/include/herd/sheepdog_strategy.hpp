// The interface every sheepdog strategy implements: one control step from p_s and c_F.
#pragma once

#include "herd/geometry.hpp"
#include "herd/laws.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace herd {

/// Blocked: the strategy found that no push it can make moves the formation on (ends the run, as
/// Stalled does, with its own end_reason).
enum class Phase { Positioning, Pushing, Done, Stalled, Blocked };

const char* to_string(Phase p);

/// An edge of the desired shape: indices into the positions given to observe_sheep, and d_ij.
struct ShapeEdge {
  std::size_t from = 0, to = 0;
  double d = 0.0;  ///< metres
};

struct SheepdogConfig {
  std::vector<Vec2> waypoints;  ///< centres, start first; at least two
  Vec2 goal{0.0, 0.0};          ///< c_FF, metres; the last waypoint is pushed towards it
  double R_F = 0.0;             ///< metres
  double speed = 1.0;           ///< k, m/s
  ControlParams params;
  double stall_after_s = 5.0;   ///< pbar unreachable this long (simulated seconds) -> Stalled
  std::vector<ShapeEdge> edges; ///< the formation's edges, for strategies that watch its shape
};

struct SheepdogStep {
  Vec2 v{0.0, 0.0};             ///< commanded velocity, m/s
  Phase phase = Phase::Positioning;
  std::size_t waypoint = 1;     ///< index of p_d in waypoints
  std::vector<std::string> events;  ///< what changed in this step, for events.log
};

/// A sheepdog strategy: herd-sheepdog, run_local and herd run --in-process drive one of these.
class SheepdogStrategy {
 public:
  virtual ~SheepdogStrategy() = default;
  /// Every sheep's position, in the formation's id order, before step(): the sheepdog observes
  /// everything. The paper's laws do not use it.
  virtual void observe_sheep(const std::vector<Vec2>& positions) { (void)positions; }
  /// One control step at simulated time t (seconds).
  virtual SheepdogStep step(const Vec2& p_s, const Vec2& c_F, double t) = 0;
  /// Resume from a known phase and waypoint (after a restart).
  virtual void restore(Phase phase, std::size_t waypoint) = 0;
  virtual Phase phase() const = 0;
  virtual std::size_t waypoint() const = 0;
  virtual const SheepdogConfig& config() const = 0;
};

}  // namespace herd
