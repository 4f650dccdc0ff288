// What DDS threads tell the tick loop between ticks: agents' liveliness and injected faults.
#pragma once

#include "herd.h"

#include <deque>
#include <mutex>

namespace herd::world {

class Notices {
 public:
  struct Liveliness {
    int agent;
    bool alive;
  };
  struct Refused {
    int agent;
    unsigned version;
  };
  /// Everything told since the last take, each kind in arrival order.
  struct Batch {
    std::deque<Liveliness> liveliness;
    std::deque<msg::FaultNotice> faults;
    std::deque<Refused> refused;  ///< hellos of another protocol version
    std::deque<int> unknown;      ///< hellos for agent ids the scenario does not have
  };

  void liveliness(int agent, bool alive) {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.liveliness.push_back({agent, alive});
  }
  /// A hello of another protocol version (DDS thread).
  void refused(int agent, unsigned version) {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.refused.push_back({agent, version});
  }
  /// A hello for an agent id the scenario does not have (DDS thread).
  void unknown(int agent) {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.unknown.push_back(agent);
  }
  void fault(const msg::FaultNotice& notice) {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.faults.push_back(notice);
  }
  /// Moves everything told since the last call to the end of `into`'s queues, which the tick
  /// loop empties as it handles each kind (startup handles the hellos only, the rest waits).
  void take(Batch& into) {
    std::lock_guard<std::mutex> lock(mutex_);
    append(into.liveliness, queued_.liveliness);
    append(into.faults, queued_.faults);
    append(into.refused, queued_.refused);
    append(into.unknown, queued_.unknown);
  }

 private:
  template <class T>
  static void append(std::deque<T>& to, std::deque<T>& from) {
    to.insert(to.end(), from.begin(), from.end());
    from.clear();
  }

  std::mutex mutex_;
  Batch queued_;
};

}  // namespace herd::world
