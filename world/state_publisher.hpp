// The world's state for observers (herd/state): the whole state at a tick, at most kMaxRateHz
// samples per second of wall time, so that a viewer never slows a lockstep run.
#pragma once

#include "herd/dds/convert.hpp"
#include "herd/dds/node.hpp"
#include "herd/sheepdog_controller.hpp"
#include "herd/world_model.hpp"

#include "herdPubSubTypes.h"

#include <cstdint>
#include <string>

namespace herd::world {

class StatePublisher {
 public:
  /// About the rate of a display; a lockstep world ticks 100 times faster.
  static constexpr double kMaxRateHz = 30.0;

  StatePublisher(dds::Node& node, const std::string& run_id, const Scenario& scenario,
                 const std::string& run_dir);

  /// True when the last sample is at least 1 / kMaxRateHz of wall time old (or there was none).
  bool due() const;

  /// Publishes the world as it is now. `agents[id].up` says whether agent id is up; each of
  /// `windows` has kind, process, from and to (< 0: open). Templates, so that the world's own
  /// bookkeeping types need not be shared.
  template <class Agents, class Windows>
  void publish(const WorldModel& world, Phase phase, std::size_t waypoint, double distortion,
               const Agents& agents, const Windows& windows) {
    auto& bodies = sample_.bodies();
    for (std::size_t id = 0; id < bodies.size() && id < agents.size(); ++id) bodies[id].up(agents[id].up);
    auto& out = sample_.fault_windows();
    out.resize(windows.size());
    for (std::size_t k = 0; k < windows.size(); ++k) {
      out[k].kind(dds::fault_kind(windows[k].kind));
      out[k].process(windows[k].process);
      out[k].from(windows[k].from);
      out[k].to(windows[k].to);
    }
    send(world, phase, waypoint, distortion);
  }

 private:
  void send(const WorldModel& world, Phase phase, std::size_t waypoint, double distortion);

  dds::Writer<msg::WorldState>* writer_;
  msg::WorldState sample_;
  std::int64_t last_ns_ = 0;
  std::int64_t first_ns_ = 0;  // wall time of the first sample, at tick 0
};

}  // namespace herd::world
