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

  void liveliness(int agent, bool alive) {
    std::lock_guard<std::mutex> lock(mutex_);
    liveliness_.push_back({agent, alive});
  }
  /// A hello of another protocol version (DDS thread).
  void refused(int agent, unsigned version) {
    std::lock_guard<std::mutex> lock(mutex_);
    refused_.push_back({agent, version});
  }
  struct Refused {
    int agent;
    unsigned version;
  };
  std::deque<Refused> take_refused() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::deque<Refused> out;
    out.swap(refused_);
    return out;
  }
  /// A hello for an agent id the scenario does not have (DDS thread).
  void unknown(int agent) {
    std::lock_guard<std::mutex> lock(mutex_);
    unknown_.push_back(agent);
  }
  std::deque<int> take_unknown() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::deque<int> out;
    out.swap(unknown_);
    return out;
  }
  void fault(const msg::FaultNotice& notice) {
    std::lock_guard<std::mutex> lock(mutex_);
    faults_.push_back(notice);
  }
  /// Everything since the last call, in arrival order.
  void take(std::deque<Liveliness>& liveliness, std::deque<msg::FaultNotice>& faults) {
    std::lock_guard<std::mutex> lock(mutex_);
    liveliness.swap(liveliness_);
    faults.swap(faults_);
  }

 private:
  std::mutex mutex_;
  std::deque<Liveliness> liveliness_;
  std::deque<msg::FaultNotice> faults_;
  std::deque<Refused> refused_;
  std::deque<int> unknown_;
};

}  // namespace herd::world
