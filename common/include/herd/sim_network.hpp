// The network in simulated time: for each message between the world and an agent, the tick it
// arrives at or that it never does, drawn from the plan's seed, and the newest-arrived rule a
// receiver reads its messages by. The world and herd run --in-process share it, so both write the
// same bytes whatever the machine or its load.
#pragma once

#include "herd/fault_plan.hpp"
#include "herd/loss_model.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace herd {

/// What a message the model loses becomes. Reliable: the writer repairs it, one attempt after
/// another, so it arrives late but arrives; best effort: it is gone.
enum class SimDelivery { BestEffort, Reliable };
/// best_effort for the QoS sets named best_effort..., reliable for the others.
SimDelivery sim_delivery(const std::string& qos);
const char* to_string(SimDelivery d);

/// Whether any link rule of `plan` acts in simulated time.
bool has_simulated_links(const FaultPlan& plan);
/// Whether any link rule of `plan` acts on the wire, in wall-clock time.
bool has_wall_links(const FaultPlan& plan);
/// Whether the plan needs the fault transport on the wire: a link rule on the wall clock, a
/// crash or a partition.
bool has_wire_faults(const FaultPlan& plan);

/// Whole ticks a delay of `ms` takes: a message arrives at the first tick at or after the
/// moment it was sent plus its delay (0 ms: the tick it was sent at).
std::uint64_t delay_ticks(double ms, double dt);

class SimNetwork {
 public:
  /// Attempts a reliable writer makes before the model gives a message up (a link that loses
  /// every message loses it under reliable too).
  static constexpr std::uint32_t kMaxAttempts = 64;

  SimNetwork(const FaultPlan& plan, double dt, SimDelivery delivery);

  /// The tick a message from `sender` to `receiver`, sent at tick `sent`, arrives at; nullopt:
  /// lost. A function of (seed, sender, receiver, sent) alone, whatever the order of the calls,
  /// as long as each link's calls go forward in `sent` within 4096 ticks (Gilbert-Elliott).
  std::optional<std::uint64_t> arrival(const std::string& sender, const std::string& receiver, std::uint64_t sent);

  SimDelivery delivery() const { return delivery_; }

 private:
  LinkModel* model(const std::string& sender, const std::string& receiver);

  FaultPlan plan_;
  double dt_;
  SimDelivery delivery_;
  std::map<std::pair<std::string, std::string>, std::unique_ptr<LinkModel>> models_;  // null: clean link
};

/// Messages in flight to one receiver, and the newest-arrived rule: of the messages that have
/// arrived, the receiver uses the one sent last, once; an older one that arrives after it (jitter
/// reorders) is never used.
template <class T>
class DelayLine {
 public:
  struct Taken {
    std::uint64_t sent = 0;
    T payload;
  };

  void send(std::uint64_t sent, std::uint64_t arrives, T payload) {
    flight_.push_back({sent, arrives, std::move(payload)});
  }

  /// The newest-sent message arrived by tick `now` and newer than every one taken before.
  std::optional<Taken> take(std::uint64_t now) {
    std::optional<Taken> out;
    std::vector<InFlight> left;
    for (InFlight& m : flight_) {
      if (m.arrives > now) {
        left.push_back(std::move(m));
      } else if ((!last_ || m.sent > *last_) && (!out || m.sent > out->sent)) {
        out = Taken{m.sent, std::move(m.payload)};
      }
    }
    if (out) last_ = out->sent;
    flight_.clear();
    for (InFlight& m : left)
      if (!last_ || m.sent > *last_) flight_.push_back(std::move(m));
    return out;
  }

  std::size_t in_flight() const { return flight_.size(); }

 private:
  struct InFlight {
    std::uint64_t sent = 0, arrives = 0;
    T payload;
  };
  std::vector<InFlight> flight_;
  std::optional<std::uint64_t> last_;
};

}  // namespace herd
