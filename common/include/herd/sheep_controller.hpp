// One sheep's law, chosen by its role: turns its observation into a velocity command.
#pragma once

#include "herd/laws.hpp"
#include "herd/sheep_law.hpp"

#include <vector>

namespace herd {

/// The paper's law, `paper` in the law registry.
class SheepController : public SheepLaw {
 public:
  SheepController(const Formation& formation, int id, const ControlParams& params, double v_max);

  /// The commanded velocity, m/s. Never NaN; zero when a target is missing from obs.
  Vec2 command(const SheepObservation& obs) const override;

  int id() const override { return id_; }
  Role role() const override { return role_; }

 private:
  struct Target {
    int id;
    double d;  // d_ij, metres
  };
  int id_;
  Role role_;
  std::vector<Target> targets_;
  int side_ = 1;  // ordinary follower: side of the line j -> l it sits on in the desired shape
  ControlParams params_;
  double v_max_;
};

}  // namespace herd
