// A sheepdog strategy written against the herd C++ SDK: one class. The paper's two laws
// (positioning at pbar, 2 R_F behind c_F, then pushing c_F towards the waypoint p_d) along the
// plan's waypoints, from the library's law primitives (herd/laws.hpp); unlike herd's own it
// does not report a pbar it cannot stand on (no stall).
#include <herd/agent.hpp>
#include <herd/laws.hpp>

#include <algorithm>
#include <memory>

namespace {

class StraightDog : public herd::SheepdogStrategy {
 public:
  explicit StraightDog(herd::SheepdogConfig config) : config_(std::move(config)) {}

  herd::SheepdogStep step(const herd::Vec2& p_s, const herd::Vec2& c_F, double) override {
    herd::SheepdogStep s;
    const herd::ControlParams& c = config_.params;
    // Pushing ends when c_F is within tol_waypoint of the waypoint: the next one, or the goal.
    if (phase_ == herd::Phase::Pushing && (c_F - p_d()).norm() < c.tol_waypoint) {
      if (last()) {
        phase_ = herd::Phase::Done;
        s.events.push_back("goal reached");
      } else {
        ++waypoint_;
        phase_ = herd::Phase::Positioning;
        s.events.push_back("phase positioning towards waypoint " + std::to_string(waypoint_));
      }
    }
    // Positioning ends when the sheepdog stands at pbar, 2 R_F behind c_F.
    if (phase_ == herd::Phase::Positioning && (p_s - herd::pbar(c_F, p_d(), config_.R_F)).norm() < c.tol_position) {
      phase_ = herd::Phase::Pushing;
      s.events.push_back("phase pushing towards waypoint " + std::to_string(waypoint_));
    }
    if (phase_ == herd::Phase::Positioning)
      s.v = herd::positioning_velocity(p_s, c_F, p_d(), config_.R_F, config_.speed);
    else if (phase_ == herd::Phase::Pushing)
      s.v = herd::pushing_velocity(p_s, c_F, p_d(), config_.R_F, c.eta_bar, config_.speed);
    s.phase = phase_;
    s.waypoint = waypoint_;
    return s;
  }
  void restore(herd::Phase phase, std::size_t waypoint) override {
    phase_ = phase;
    waypoint_ = std::min(std::max<std::size_t>(waypoint, 1), config_.waypoints.size() - 1);
  }
  herd::Phase phase() const override { return phase_; }
  std::size_t waypoint() const override { return waypoint_; }
  const herd::SheepdogConfig& config() const override { return config_; }

 private:
  bool last() const { return waypoint_ + 1 >= config_.waypoints.size(); }
  herd::Vec2 p_d() const { return last() ? config_.goal : config_.waypoints[waypoint_]; }

  herd::SheepdogConfig config_;
  herd::Phase phase_ = herd::Phase::Positioning;
  std::size_t waypoint_ = 1;
};

}  // namespace

// The same flags as herd-sheepdog: --domain D [--run-id R] ...
int main(int argc, char** argv) {
  return herd::run_sheepdog(
      argc, argv,
      [](const herd::SheepdogConfig& config, const herd::GridMap&) { return std::make_unique<StraightDog>(config); },
      "my-sheepdog");
}
