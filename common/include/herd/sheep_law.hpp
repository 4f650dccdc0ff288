// The interface every sheep law implements: one sheep's observation in, its velocity out.
#pragma once

#include "herd/formation.hpp"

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

/// A sheep's law: herd-sheep drives one of these.
class SheepLaw {
 public:
  virtual ~SheepLaw() = default;
  /// The commanded velocity, m/s. Never NaN.
  virtual Vec2 command(const SheepObservation& obs) const = 0;
  virtual int id() const = 0;
  virtual Role role() const = 0;
};

}  // namespace herd
