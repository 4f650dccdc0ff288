// Message faults on the wire: a Fast DDS ChainingTransport around UDPv4 that drops and delays
// the datagrams a process receives, per the fault plan's links, and cuts a partitioned process
// off in both directions. Faults act below DDS, so the middleware reacts for real.
#include "herd/dds/fault_transport.hpp"

#include "herd/dds/process.hpp"
#include "herd/loss_model.hpp"

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>

#include <algorithm>
#include <csignal>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <queue>
#include <thread>
#include <vector>

namespace herd::dds {

namespace frtps = eprosima::fastrtps::rtps;
namespace fdrtps = eprosima::fastdds::rtps;

void PeerRegistry::add(const GuidPrefix& prefix, const std::string& name) {
  std::unique_lock lock(mutex_);
  names_[prefix] = name;
}

void PeerRegistry::remove(const GuidPrefix& prefix) {
  std::unique_lock lock(mutex_);
  names_.erase(prefix);
}

std::optional<std::string> PeerRegistry::name_of(const GuidPrefix& prefix) const {
  std::shared_lock lock(mutex_);
  if (auto it = names_.find(prefix); it != names_.end()) return it->second;
  return std::nullopt;
}

namespace {

std::atomic<bool> g_partitioned{false};
std::atomic<bool> g_armed{false};
extern "C" void on_partition_signal(int sig) { g_partitioned = (sig == SIGUSR1); }

/// The first DATA or DATA_FRAG submessage of an RTPS datagram: which writer, which sample.
struct DataId {
  std::uint64_t writer = 0;    // entity id (and fragment number, for DATA_FRAG)
  std::uint64_t sequence = 0;
};

std::uint32_t read32(const std::uint8_t* p, bool little) {
  return little ? (std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24)
                : (std::uint32_t(p[3]) | std::uint32_t(p[2]) << 8 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[0]) << 24);
}

std::optional<DataId> first_data(const std::uint8_t* buf, std::uint32_t size) {
  constexpr std::uint8_t kData = 0x15, kDataFrag = 0x16;
  std::uint32_t at = 20;  // RTPS header: "RTPS", version, vendor, GUID prefix
  while (at + 4 <= size) {
    const std::uint8_t id = buf[at];
    const bool little = buf[at + 1] & 0x01;
    const std::uint16_t len = little ? std::uint16_t(buf[at + 2] | buf[at + 3] << 8)
                                     : std::uint16_t(buf[at + 3] | buf[at + 2] << 8);
    const std::uint8_t* body = buf + at + 4;
    if ((id == kData || id == kDataFrag) && at + 4 + 20 <= size) {
      DataId d;
      // extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4) writerSN(high 4, low 4)
      d.writer = read32(body + 8, false);
      d.sequence = (std::uint64_t(read32(body + 12, little)) << 32) | read32(body + 16, little);
      if (id == kDataFrag && at + 4 + 24 <= size) d.writer |= std::uint64_t(read32(body + 20, little)) << 32;
      return d;
    }
    if (len == 0) break;  // the last submessage runs to the end of the datagram
    at += 4 + len;
  }
  return std::nullopt;
}

class FaultTransport : public fdrtps::ChainingTransport {
 public:
  explicit FaultTransport(const FaultTransportDescriptor& d)
      : fdrtps::ChainingTransport(d), descriptor_(d), delivery_([this] { deliver_delayed(); }) {}

  ~FaultTransport() override {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      stopping_ = true;
    }
    queue_cv_.notify_all();
    delivery_.join();
  }

  fdrtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  bool OpenInputChannel(const frtps::Locator_t& loc, fdrtps::TransportReceiverInterface* receiver,
                        uint32_t max_message_size) override {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      closed_.erase(std::remove_if(closed_.begin(), closed_.end(),
                                   [&](const frtps::Locator_t& c) { return DoInputLocatorsMatch(c, loc); }),
                    closed_.end());
    }
    return fdrtps::ChainingTransport::OpenInputChannel(loc, receiver, max_message_size);
  }

  // Only this channel's receiver goes away: what is delayed for the participant's other
  // channels (Fast DDS closes them one at a time) is still theirs to receive.
  bool CloseInputChannel(const frtps::Locator_t& loc) override {
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      closed_.push_back(loc);
      decltype(queue_) kept;
      for (; !queue_.empty(); queue_.pop())
        if (!DoInputLocatorsMatch(queue_.top().local, loc)) kept.push(queue_.top());
      queue_.swap(kept);
      // A delayed delivery to this channel in progress finishes first. Waiting releases the lock,
      // which a receive thread that the low-level transport joins below may be waiting for.
      delivered_cv_.wait(lock, [&] { return !delivering_ || !DoInputLocatorsMatch(*delivering_, loc); });
    }
    return fdrtps::ChainingTransport::CloseInputChannel(loc);
  }

  bool send(frtps::SenderResource* low, const frtps::octet* buf, uint32_t size,
            frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    if (g_partitioned) {
      ++descriptor_.counters->partition_out;
      return true;  // on the wire, a cut-off host's datagrams simply vanish
    }
    return low->send(buf, size, begin, end, timeout);
  }

  void receive(fdrtps::TransportReceiverInterface* next, const frtps::octet* buf, uint32_t size,
               const frtps::Locator_t& local, const frtps::Locator_t& remote) override {
    ++descriptor_.counters->received;
    if (g_partitioned) {
      ++descriptor_.counters->partition_in;
      return;
    }
    const Link link = g_armed && size >= 20 && std::memcmp(buf, "RTPS", 4) == 0 ? link_from(buf) : Link{};
    if (!link.model) return deliver(next, buf, size, local, remote);

    double delay = 0.0;
    {
      std::lock_guard<std::mutex> lock(model_mutex_);
      bool drop;
      std::uint64_t key;
      if (const auto d = first_data(buf, size)) {
        const std::uint64_t stream = mix(link.sender_hash, d->writer);
        const std::uint32_t attempt = attempts_[{stream, d->sequence}]++;
        // A retransmission crosses the link later, when a Gilbert-Elliott chain has moved on:
        // its fate is read further down the chain, not from the state that lost the original.
        drop = link.model->drop_data(stream, d->sequence + 16ull * attempt, attempt);
        key = mix(mix(stream, d->sequence), attempt);
      } else {
        drop = link.model->drop_other();
        key = mix(link.sender_hash, ++other_counter_);
      }
      if (attempts_.size() > 100000) attempts_.clear();  // bounded; old samples are long settled
      if (drop) {
        ++descriptor_.counters->dropped;
        return;
      }
      delay = link.model->delay_ms(key);
    }
    if (delay <= 0.0) return deliver(next, buf, size, local, remote);
    ++descriptor_.counters->delayed;
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (closed(local)) return;
    queue_.push({std::chrono::steady_clock::now() + std::chrono::microseconds(long(delay * 1000)), next_id_++, next,
                 std::vector<std::uint8_t>(buf, buf + size), local, remote});
    queue_cv_.notify_one();
  }

 private:
  struct Pending {
    std::chrono::steady_clock::time_point due;
    std::uint64_t id;  // keeps equal due times in arrival order
    fdrtps::TransportReceiverInterface* next;
    std::vector<std::uint8_t> data;
    frtps::Locator_t local, remote;
    bool operator>(const Pending& o) const { return due != o.due ? due > o.due : id > o.id; }
  };

  struct Link {
    LinkModel* model = nullptr;  // nullptr: no rule applies
    std::uint64_t sender_hash = 0;
  };

  /// The model of the link from this datagram's sender to us.
  Link link_from(const frtps::octet* buf) {
    GuidPrefix prefix;
    std::memcpy(prefix.data(), buf + 8, prefix.size());
    const auto sender = descriptor_.peers->name_of(prefix);
    if (!sender) return {};  // not discovered yet: discovery itself must get through once
    std::lock_guard<std::mutex> lock(model_mutex_);
    auto it = models_.find(*sender);
    if (it == models_.end()) {
      const LinkFault* rule = descriptor_.plan.link(*sender, descriptor_.self);
      std::unique_ptr<LinkModel> model;
      // A rule in simulated time is the world's to model: on the wire that link is clean.
      if (rule && rule->clock == LinkClock::Wall) model = std::make_unique<LinkModel>(*rule, link_seed(descriptor_.plan.seed, *sender, descriptor_.self));
      it = models_.emplace(*sender, std::move(model)).first;
    }
    return {it->second.get(), mix(*sender, 0)};
  }

  // Fast DDS's message receiver is not meant to be entered by two threads at once; the delay
  // thread and the transport's own receive threads take turns here.
  void deliver(fdrtps::TransportReceiverInterface* next, const frtps::octet* buf, uint32_t size,
               const frtps::Locator_t& local, const frtps::Locator_t& remote) {
    std::lock_guard<std::mutex> lock(deliver_mutex_);
    next->OnDataReceived(buf, size, local, remote);
  }

  void deliver_delayed() {
    std::unique_lock<std::mutex> lock(queue_mutex_);
    while (!stopping_) {
      if (queue_.empty()) {
        queue_cv_.wait(lock);
        continue;
      }
      // A copy: wait_until reads its deadline again after waking, and while it waits a push or a
      // channel's close may have moved or freed the queue's top.
      if (const auto due = queue_.top().due; std::chrono::steady_clock::now() < due) {
        queue_cv_.wait_until(lock, due);
        continue;
      }
      Pending p = queue_.top();
      queue_.pop();
      delivering_ = p.local;
      lock.unlock();
      deliver(p.next, p.data.data(), static_cast<uint32_t>(p.data.size()), p.local, p.remote);
      lock.lock();
      delivering_.reset();
      delivered_cv_.notify_all();
    }
  }

  bool closed(const frtps::Locator_t& local) const {  // with queue_mutex_ held
    return std::any_of(closed_.begin(), closed_.end(),
                       [&](const frtps::Locator_t& c) { return DoInputLocatorsMatch(c, local); });
  }

  FaultTransportDescriptor descriptor_;
  std::mutex model_mutex_;
  std::map<std::string, std::unique_ptr<LinkModel>> models_;  // by sender; nullptr: no rule
  std::map<std::pair<std::uint64_t, std::uint64_t>, std::uint32_t> attempts_;
  std::uint64_t other_counter_ = 0;
  std::mutex deliver_mutex_;
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::condition_variable delivered_cv_;  // a delayed delivery finished
  std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> queue_;
  std::uint64_t next_id_ = 0;
  bool stopping_ = false;
  std::vector<frtps::Locator_t> closed_;           // input channels closed: nothing is queued for them
  std::optional<frtps::Locator_t> delivering_;     // the channel of the delayed delivery in progress
  std::thread delivery_;
};

}  // namespace

void install_partition_signals() { handle_signals({SIGUSR1, SIGUSR2}, on_partition_signal); }

bool partitioned() { return g_partitioned.load(); }

void arm_message_faults() { g_armed = true; }

bool message_faults_armed() { return g_armed.load(); }

FaultTransportDescriptor::FaultTransportDescriptor(
    std::shared_ptr<fdrtps::TransportDescriptorInterface> low, FaultPlan plan_, std::string self_,
    std::shared_ptr<PeerRegistry> peers_, std::shared_ptr<FaultCounters> counters_)
    : fdrtps::ChainingTransportDescriptor(std::move(low)),
      plan(std::move(plan_)),
      self(std::move(self_)),
      peers(std::move(peers_)),
      counters(std::move(counters_)) {}

fdrtps::TransportInterface* FaultTransportDescriptor::create_transport() const {
  return new FaultTransport(*this);
}

}  // namespace herd::dds
