// One run per domain: the world listens to the scenario topic it announces on, and notices a
// world of another run there (two runs that share a domain would otherwise mix their agents).
#pragma once

#include "herd/dds/node.hpp"

#include "herdPubSubTypes.h"

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace herd::world {

class RunGuard {
 public:
  /// Subscribes `node` to herd/scenario; announcements of `run_id` (our own) are ignored.
  RunGuard(dds::Node& node, std::string run_id);

  /// What another run announced on this domain ("another run (id X, scenario S from F) ..."),
  /// once one did.
  std::optional<std::string> rival() const;

  /// Before leaving for a rival: waits, at most `timeout`, until the rival's world has matched
  /// `announcer` (this world's scenario writer, which has just announced) and acknowledged the
  /// announcement, or has left the domain. Either world may be the first to hear of the other,
  /// and a world that left at once would leave the other serving a domain it shares; this way
  /// both learn of each other. False on timeout (the rival may not know of this run).
  bool tell_rival(dds::Writer<msg::ScenarioAnnouncement>& announcer, std::chrono::milliseconds timeout) const;

 private:
  // What the reader's callback writes, owned by the callback as well: a guard may die before the
  // node it listens on has closed (WorldApp declares it after its node).
  struct Seen {
    std::mutex mutex;
    std::optional<std::string> rival;
    dds::ParticipantPrefix participant;
  };
  std::shared_ptr<Seen> seen_ = std::make_shared<Seen>();
  dds::Reader<msg::ScenarioAnnouncement>* reader_ = nullptr;
};

}  // namespace herd::world
