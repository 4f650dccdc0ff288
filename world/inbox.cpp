// Where the world collects the agents' commands as they arrive on DDS threads.
#include "inbox.hpp"

#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <algorithm>

namespace herd::world {

Inbox::Inbox(int agents)
    : waiting_(agents, false), slot_(agents), newest_(agents), hello_(agents, false), gone_(agents, false),
      counts_(agents) {}

void Inbox::deliver(const msg::Command& command) {
  const std::int64_t now = now_ns();
  const int id = command.agent();
  std::lock_guard<std::mutex> lock(mutex_);
  if (id < 0 || id >= static_cast<int>(slot_.size())) return;
  counts_[id].commands.received(command.seq());
  counts_[id].observations.report(command.observations_received(), command.observations_lost());
  if (command.tick() > published_) {
    if (counts_[id].wrong_tick++ == 0) wrong_ticks_.push_back({id, command.tick(), published_});
    return;
  }
  if (gone_[id]) return;  // written before its writer left, delivered after: counted, never applied
  newest_[id] = Arrival{command, now};
  if (command.tick() == expected_ && !slot_[id]) {
    // Also from an agent the world stopped waiting for: that is how it learns it is back.
    slot_[id] = Arrival{command, now};
    if (waiting_[id] && --pending_ == 0) cv_.notify_all();
  } else if (command.tick() < expected_) {
    late_.push_back(Arrival{command, now});
  }
}

void Inbox::published(std::uint64_t tick) {
  std::lock_guard<std::mutex> lock(mutex_);
  published_ = tick;
}

std::vector<Inbox::WrongTick> Inbox::take_wrong_ticks() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<WrongTick> out;
  out.swap(wrong_ticks_);
  return out;
}

void Inbox::expect(std::uint64_t tick, const std::vector<bool>& waiting) {
  std::lock_guard<std::mutex> lock(mutex_);
  expected_ = tick;
  published_ = std::max(published_, tick);  // its observations go out next
  waiting_ = waiting;
  pending_ = 0;
  for (std::size_t id = 0; id < slot_.size(); ++id) {
    slot_[id].reset();
    pending_ += waiting_[id] ? 1 : 0;
  }
}

void Inbox::wait_all(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_until(lock, deadline, [this] { return pending_ <= 0; });
}

void Inbox::abandon(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (id < 0 || id >= static_cast<int>(waiting_.size())) return;
  gone_[id] = true;
  newest_[id].reset();  // realtime: an agent that left is not back with its last command
  if (!waiting_[id]) return;
  waiting_[id] = false;
  if (!slot_[id] && --pending_ == 0) cv_.notify_all();
}

std::vector<std::optional<Inbox::Arrival>> Inbox::take_expected() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto out = slot_;
  for (auto& s : slot_) s.reset();
  return out;
}

void Inbox::rejoined(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (id >= 0 && id < static_cast<int>(gone_.size())) gone_[id] = false;
}

std::vector<Inbox::Arrival> Inbox::take_late() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Arrival> out;
  out.swap(late_);
  return out;
}

std::vector<std::optional<Inbox::Arrival>> Inbox::take_newest() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto out = newest_;
  for (auto& s : newest_) s.reset();
  return out;
}

std::vector<Inbox::LinkCounts> Inbox::link_counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

void Inbox::hello(int agent) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (agent < 0 || agent >= static_cast<int>(hello_.size())) return;
  hello_[agent] = true;
}

std::vector<bool> Inbox::take_hellos() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto out = hello_;
  std::fill(hello_.begin(), hello_.end(), false);
  return out;
}

}  // namespace herd::world
