// A digest of every row's full-precision state: two runs with equal digests went through the same
// states bit for bit, which trajectory.csv's six decimals cannot show.
#pragma once

#include "herd/sheepdog_controller.hpp"
#include "herd/world_model.hpp"

#include <cstdint>
#include <string>

namespace herd {

/// FNV-1a (64 bits) over each row's tick, t, phase, waypoint and every agent's position, taken as
/// the bits of the doubles, in agent id order (the sheepdog first).
class StateDigest {
 public:
  void add(const WorldModel& world, Phase phase, std::size_t waypoint);
  std::uint64_t value() const { return h_; }
  /// 16 hex digits: summary.json's state_digest.
  std::string hex() const;
  /// After a checkpoint: goes on from the digest of the rows before it.
  void restore(std::uint64_t value) { h_ = value; }
  static StateDigest from(std::uint64_t value) {
    StateDigest d;
    d.h_ = value;
    return d;
  }
  /// 16 hex digits back into a value; false when `text` is not one.
  static bool parse(const std::string& text, std::uint64_t& value);

 private:
  void bytes(const void* data, std::size_t n);
  std::uint64_t h_ = 14695981039346656037ull;  // the FNV-1a 64 offset basis
};

}  // namespace herd
