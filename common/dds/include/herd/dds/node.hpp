// One DDS participant built from the project's XML profiles, with typed writers and readers.
#pragma once

#include "herd/dds/topics.hpp"
#include "herd/fault_plan.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/Locator.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace herd::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The profiles file: $HERD_PROFILES, else <dir of this executable>/../share/herd/herd_profiles.xml
/// when it exists, else the installed package's (set_installed_profiles), else the first path.
std::string profiles_file();
/// The profiles file of the installed package an agent was built against: herd/agent.hpp calls
/// it for every agent built with find_package(herd), which names the file to its compiler.
void set_installed_profiles(const std::string& path);

/// Loads the profiles file into Fast DDS once per process. Throws DdsError.
void load_profiles();

/// The GUID prefix that names a participant on the wire.
using ParticipantPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

/// Counts matches and lets a thread wait for them; shared by writers and readers. Knows which
/// participants the matched endpoints belong to.
class MatchCounter {
 public:
  /// `peer`: the endpoint that matched (change > 0) or left (change < 0).
  void update(int current, const fdds::InstanceHandle_t& peer = {}, int change = 0);
  int current() const { return current_.load(); }
  /// Waits until at least n peers are matched; false on timeout.
  bool wait_for(int n, std::chrono::milliseconds timeout) const;
  /// Whether an endpoint of the participant `prefix` is matched now.
  bool matched_with(const ParticipantPrefix& prefix) const;

 private:
  std::atomic<int> current_{0};
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::multiset<ParticipantPrefix> peers_;
};

/// The remote participants that left (closed, or their lease ran out), as one node heard of it,
/// for a process that must not close before another has gone (AgentSession::serve).
class Departures {
 public:
  void left(const ParticipantPrefix& prefix);
  /// Waits until the participant `prefix` has left; false after `timeout`, or as soon as
  /// `give_up()` (checked every 100 ms) says so.
  bool wait_for(const ParticipantPrefix& prefix, std::chrono::milliseconds timeout,
                const std::function<bool()>& give_up) const;
  /// How many participants left since the node was made.
  std::size_t count() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::set<ParticipantPrefix> gone_;
};

/// "timeout", "out of resources", ...: why DDS refused a write.
std::string return_code_name(int code);

template <class T>
class Writer : public fdds::DataWriterListener {
 public:
  /// Hands `sample` to DDS; false when DDS refused it (its history full past the blocking time,
  /// out of resources, not enabled). A refused sample was never sent: a caller that numbers its
  /// samples gives the number to the next one, so that receivers, who count gaps as losses on
  /// the network, never count it as lost. failures() and last_failure() tell them apart.
  [[nodiscard]] bool write(const T& sample) {
    const auto rc = writer_->write(const_cast<T*>(&sample), fdds::HANDLE_NIL);
    if (rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) return true;
    last_failure_ = static_cast<int>(rc());
    failures_.fetch_add(1);
    return false;
  }
  /// Writes DDS refused since this writer was made.
  std::uint64_t failures() const { return failures_.load(); }
  /// Why the last refused write was refused ("" before any).
  std::string last_failure() const { return failures() ? return_code_name(last_failure_.load()) : ""; }
  const MatchCounter& matched() const { return matched_; }
  fdds::DataWriter* raw() { return writer_; }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched_.update(s.current_count, s.last_subscription_handle, s.current_count_change);
  }

 private:
  friend class Node;
  fdds::DataWriter* writer_ = nullptr;
  MatchCounter matched_;
  std::atomic<std::uint64_t> failures_{0};
  std::atomic<int> last_failure_{0};
};

template <class T>
class Reader : public fdds::DataReaderListener {
 public:
  using Callback = std::function<void(T&, const fdds::SampleInfo&)>;
  const MatchCounter& matched() const { return matched_; }
  fdds::DataReader* raw() { return reader_; }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) callback_(sample_, info);
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_.update(s.current_count, s.last_publication_handle, s.current_count_change);
    if (on_matched) on_matched(s.current_count, s.current_count_change);
  }

  /// Runs on a DDS thread when a writer matches (change > 0) or leaves (change < 0): a writer
  /// leaves when its participant closes or its participant lease runs out.
  using MatchCallback = std::function<void(int current, int change)>;

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  friend class Node;
  fdds::DataReader* reader_ = nullptr;
  Callback callback_;
  // Given to Node::reader only, never assigned later: the reader is enabled as it is made, and a
  // DDS thread may call this while an assignment after creation is still writing it.
  MatchCallback on_matched;
  T sample_;
  MatchCounter matched_;
};

/// How a process's participant is built.
struct NodeOptions {
  std::string qos = "reliable";  ///< QoS set of the per-tick topics ("reliable", "best_effort")
  /// "udp" (participant profile kParticipantProfile) or "shm" (kParticipantProfileShm).
  std::string transport = kTransportUdp;
  /// A fault plan puts the fault transport (fault_transport.hpp) around UDP, which it forces:
  /// shared-memory traffic would bypass every rule.
  std::optional<FaultPlan> faults;
  std::string process;           ///< this process's name in the plan ("world", "sheep-3")
  /// Keystore directory (`herd keys`): DDS Security with the identity in <keys>/<process>/
  /// (security.hpp). Empty: no security.
  std::string keys;
  /// kDiscoverySimple, or kDiscoveryStatic: participants found as in SIMPLE, their endpoints
  /// declared in `static_endpoints` (static_endpoints.hpp) and matched with no endpoint discovery
  /// traffic. Every endpoint then takes its user id from the topic table (topics.hpp).
  std::string discovery = kDiscoverySimple;
  std::string static_endpoints;  ///< the static endpoint file (kDiscoveryStatic only)
  /// "ADDRESS:PORT" of the run's hub (the world's participant): participant discovery as a
  /// unicast star, multicast off. Every other participant announces itself to the hub only and
  /// learns of no other; the hub answers each one it hears. Empty: multicast announcements.
  std::string hub;
  bool is_hub = false;  ///< this participant is the hub: it listens at `hub` (the world)
  /// "ADDRESS:PORT" of a discovery server whose client this participant is: what Fast DDS's
  /// ROS_DISCOVERY_SERVER does, without touching the process's environment. Empty: none.
  std::string discovery_server;
};

/// "127.0.0.1:7410" or "world:7410" (the name resolved now, to its first IPv4 address) as a UDPv4
/// locator. Throws DdsError naming `what` for anything else or a name that does not resolve.
eprosima::fastrtps::rtps::Locator_t udp_locator(const std::string& address_port, const std::string& what);

/// A participant on one domain. Owns every writer and reader it makes; they live as long as it.
class Node {
 public:
  /// Loads the profiles file and creates the participant from its participant profile.
  /// Throws DdsError (also for a QoS set the profiles file does not define).
  Node(int domain, const std::string& name, const NodeOptions& options = {});

  /// The profile name of a per-tick kind in this node's QoS set, e.g. "best_effort.command_writer".
  std::string per_tick(const std::string& kind) const { return options_.qos + "." + kind; }
  ~Node();
  /// Deletes the participant and everything in it; no listener runs after it returns. An owner
  /// whose listeners reach into its other members declares its Node after them (it dies first),
  /// or calls close() first in its destructor. Idempotent. False, logged as an error, when Fast
  /// DDS refused to delete the participant's entities or the participant: its listeners are then
  /// detached and the participant stays, and a later close() tries again.
  bool close();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class PubSubType>
  Writer<typename PubSubType::type>& writer(const std::string& topic, const std::string& profile) {
    auto w = std::make_unique<Writer<typename PubSubType::type>>();
    w->writer_ = make_writer(topic_for<PubSubType>(topic), profile, w.get());
    writers_.emplace_back(w->writer_, w->writer_->get_instance_handle());
    auto& ref = *w;
    listeners_.push_back(std::move(w));
    return ref;
  }

  /// `callback` runs on a DDS thread for every valid sample, `on_matched` (optional) on every
  /// match and unmatch (Reader::MatchCallback); both are in place before the reader exists.
  template <class PubSubType>
  Reader<typename PubSubType::type>& reader(
      const std::string& topic, const std::string& profile,
      typename Reader<typename PubSubType::type>::Callback callback,
      typename Reader<typename PubSubType::type>::MatchCallback on_matched = {}) {
    auto r = std::make_unique<Reader<typename PubSubType::type>>();
    r->callback_ = std::move(callback);
    r->on_matched = std::move(on_matched);
    r->reader_ = make_reader(topic_for<PubSubType>(topic), profile, r.get());
    readers_.emplace_back(r->reader_, r->reader_->get_instance_handle());
    auto& ref = *r;
    listeners_.push_back(std::move(r));
    return ref;
  }

  fdds::DomainParticipant* participant() { return participant_; }
  /// The remote participants that left while this node was open.
  const Departures& departures() const { return departures_; }
  const NodeOptions& options() const { return options_; }

  /// "herd-sheep-3" -> "sheep-3": the process name a participant name stands for.
  static std::string process_of(const std::string& participant_name);

 private:
  template <class PubSubType>
  fdds::Topic* topic_for(const std::string& name) {
    fdds::TypeSupport type(new PubSubType());
    return topic(name, type);
  }
  void open_entities();  // publisher, subscriber, the QoS set's check; throws DdsError
  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);
  fdds::DataWriter* make_writer(fdds::Topic* t, const std::string& profile,
                                fdds::DataWriterListener* l);
  fdds::DataReader* make_reader(fdds::Topic* t, const std::string& profile,
                                fdds::DataReaderListener* l);

  /// Under static discovery, the user id the static endpoint file gives this endpoint.
  void set_user_id(fdds::Topic* t, bool writer, int16_t& user_defined_id) const;

  NodeOptions options_;
  Departures departures_;  // before discovery_, whose listener writes it
  std::unique_ptr<fdds::DomainParticipantListener> discovery_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  void detach_listeners();  // after a failed close(): no listener of ours is called any more
  std::vector<std::shared_ptr<void>> listeners_;
  // The entities of listeners_ and their handles, to detach them (a handle outlives its entity).
  std::vector<std::pair<fdds::DataWriter*, fdds::InstanceHandle_t>> writers_;
  std::vector<std::pair<fdds::DataReader*, fdds::InstanceHandle_t>> readers_;
};

}  // namespace herd::dds
