// Where the world collects the agents' commands as they arrive on DDS threads.
#include "inbox.hpp"

#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

namespace herd::world {

Inbox::Inbox(int agents)
    : slot_(agents), newest_(agents), hello_(agents, false), late_(agents, 0) {}

void Inbox::deliver(const msg::Command& command) {
  const std::int64_t now = now_ns();
  const int id = command.agent();
  std::lock_guard<std::mutex> lock(mutex_);
  if (id < 0 || id >= static_cast<int>(slot_.size())) return;
  if (command.tick() == dds::kHelloTick) {
    hello_[id] = true;
    cv_.notify_all();
    return;
  }
  newest_[id] = Arrival{command, now};
  if (command.tick() == expected_ && !slot_[id]) {
    slot_[id] = Arrival{command, now};
    if (--pending_ == 0) cv_.notify_all();
  } else if (command.tick() < expected_) {
    ++late_[id];
  }
}

void Inbox::expect(std::uint64_t tick) {
  std::lock_guard<std::mutex> lock(mutex_);
  expected_ = tick;
  for (auto& s : slot_) s.reset();
  pending_ = static_cast<int>(slot_.size());
}

void Inbox::wait_all(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_until(lock, deadline, [this] { return pending_ == 0; });
}

std::vector<std::optional<Inbox::Arrival>> Inbox::take_expected() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto out = slot_;
  for (auto& s : slot_) s.reset();
  return out;
}

std::vector<std::optional<Inbox::Arrival>> Inbox::take_newest() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto out = newest_;
  for (auto& s : newest_) s.reset();
  return out;
}

std::vector<bool> Inbox::hellos() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hello_;
}

std::vector<std::uint64_t> Inbox::late() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return late_;
}

}  // namespace herd::world
