// The fate of each message on a faulty link: dropped or delivered, and after what delay. Drawn
// at random from a seeded, counter-based generator, so that the same message gets the same fate
// in every run however the threads interleave.
#pragma once

#include "herd/fault_plan.hpp"

#include <cstdint>
#include <map>
#include <string>

namespace herd {

/// splitmix64 of the combined words: a stateless, well-mixed 64-bit hash.
std::uint64_t mix(std::uint64_t a, std::uint64_t b);
std::uint64_t mix(const std::string& s, std::uint64_t b);
/// A uniform double in [0, 1) from a 64-bit hash.
double to_unit(std::uint64_t h);

/// One link's loss and delay model inside one receiving process.
class LinkModel {
 public:
  /// `seed` comes from the plan's seed and the link's endpoints (see link_seed).
  LinkModel(const LinkFault& fault, std::uint64_t seed);

  /// A data message: sample `sequence` of writer `stream`, its `attempt`-th arrival (0 first,
  /// then retransmissions). Deterministic in (seed, stream, sequence, attempt). For
  /// Gilbert-Elliott the chain state of `stream` advances once per new sequence number.
  bool drop_data(std::uint64_t stream, std::uint64_t sequence, std::uint32_t attempt);
  /// Any other message (heartbeats, acknowledgements, discovery): drawn from a sequential stream.
  bool drop_other();
  /// Delay in milliseconds for a message (0 when the link has no delay).
  double delay_ms(std::uint64_t key);

  const LinkFault& fault() const { return fault_; }

 private:
  struct Chain {
    std::uint64_t last_sequence = 0;
    bool bad = false;
    std::map<std::uint64_t, bool> recent;  // sequence -> state, for retransmissions; bounded
  };
  bool bad_at(std::uint64_t stream, std::uint64_t sequence);
  bool lose(bool bad, double u) const;

  LinkFault fault_;
  std::uint64_t seed_;
  std::uint64_t counter_ = 0;
  bool other_bad_ = false;
  std::map<std::uint64_t, Chain> chains_;
};

/// Seed of the model for messages from `sender` to `receiver`: mixes the plan's seed and both names.
std::uint64_t link_seed(std::uint64_t plan_seed, const std::string& sender, const std::string& receiver);

}  // namespace herd
