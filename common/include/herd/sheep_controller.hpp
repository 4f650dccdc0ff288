// One sheep's law, chosen by its role: turns its observation into a velocity command.
#pragma once

#include "herd/formation.hpp"
#include "herd/laws.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace herd {

/// What the world lets sheep i see (MODEL.md section 3).
struct SheepObservation {
  Vec2 self{0.0, 0.0};                         ///< p_i, metres
  std::vector<std::pair<int, Vec2>> targets;   ///< out-neighbours (id, position)
  std::optional<Vec2> sheepdog;                ///< p_s, only for a leader/coleader inside 2 R_F
  std::optional<Vec2> c_F;                     ///< centroid, sent together with p_s
};

class SheepController {
 public:
  SheepController(const Formation& formation, int id, const ControlParams& params, double v_max);

  /// The commanded velocity, m/s. Never NaN; zero when a target is missing from obs.
  Vec2 command(const SheepObservation& obs) const;

  int id() const { return id_; }
  Role role() const { return role_; }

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
