// The world's state for observers (herd/state), at a rate bounded in wall time.
#include "state_publisher.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <filesystem>

namespace herd::world {

StatePublisher::StatePublisher(dds::Node& node, const std::string& run_id, const Scenario& scenario,
                               const std::string& run_dir)
    : writer_(&node.writer<msg::WorldStatePubSubType>(dds::kStateTopic, dds::kStateWriter)) {
  sample_.run_id(run_id);
  sample_.scenario(scenario.def.name);
  std::error_code ec;
  const auto dir = std::filesystem::absolute(run_dir, ec);
  sample_.run_dir(ec ? run_dir : dir.lexically_normal().string());
  sample_.dt(scenario.def.simulation.dt);
  sample_.bodies().resize(scenario.formation.ids.size() + 1);
  for (std::size_t id = 0; id < sample_.bodies().size(); ++id) {
    sample_.bodies()[id].id(static_cast<std::int32_t>(id));
    sample_.bodies()[id].up(true);
  }
}

bool StatePublisher::due() const {
  return last_ns_ == 0 || now_ns() - last_ns_ >= static_cast<std::int64_t>(1e9 / kMaxRateHz);
}

void StatePublisher::send(const WorldModel& world, Phase phase, std::size_t waypoint, double distortion) {
  last_ns_ = now_ns();
  if (first_ns_ == 0) first_ns_ = last_ns_;
  const double wall_s = (last_ns_ - first_ns_) / 1e9;
  sample_.tick(world.tick());
  sample_.t(world.t());
  sample_.real_time_factor(wall_s > 0 ? world.t() / wall_s : 0.0);
  for (auto& b : sample_.bodies()) b.position(dds::to_msg(world.position(b.id())));
  sample_.c_F(dds::to_msg(world.c_F()));
  sample_.phase(dds::to_msg(phase));
  sample_.waypoint(static_cast<std::uint32_t>(waypoint));
  sample_.distortion(distortion);
  // Best effort for observers: a sample DDS refuses is one a viewer does without.
  (void)writer_->write(sample_);
}

}  // namespace herd::world
