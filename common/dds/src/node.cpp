// One DDS participant built from the project's XML profiles, with typed writers and readers.
#include "herd/dds/node.hpp"

#include "herd/dds/topics.hpp"
#include "herd/dds/writer_profiles.hpp"

#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/security.hpp"
#include "herd/sim_network.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/statistics/dds/domain/DomainParticipant.hpp>
#include <fastdds/statistics/topic_names.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace herd::dds {

namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
std::string& installed_profiles() {
  static std::string path;  // a function's static: set during other files' static initialisation
  return path;
}
}  // namespace

void set_installed_profiles(const std::string& path) { installed_profiles() = path; }

std::string profiles_file() {
  if (const char* env = std::getenv("HERD_PROFILES"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string beside =
      ec ? "" : (exe.parent_path().parent_path() / "share" / "herd" / "herd_profiles.xml").string();
  if (!beside.empty() && fs::exists(beside, ec)) return beside;
  return installed_profiles().empty() ? beside : installed_profiles();
}

std::string return_code_name(int code) {
  using R = ReturnCode_t;
  switch (code) {
    case R::RETCODE_OK: return "ok";
    case R::RETCODE_TIMEOUT: return "timeout (the history stayed full past the blocking time)";
    case R::RETCODE_OUT_OF_RESOURCES: return "out of resources";
    case R::RETCODE_NOT_ENABLED: return "writer not enabled";
    case R::RETCODE_PRECONDITION_NOT_MET: return "precondition not met";
    case R::RETCODE_BAD_PARAMETER: return "bad parameter";
    case R::RETCODE_ALREADY_DELETED: return "writer already deleted";
    case R::RETCODE_NOT_ALLOWED_BY_SECURITY: return "not allowed by DDS Security";
    default: return "DDS error " + std::to_string(code);
  }
}

void MatchCounter::update(int current, const fdds::InstanceHandle_t& peer, int change) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = current;
    const ParticipantPrefix prefix = eprosima::fastrtps::rtps::iHandle2GUID(peer).guidPrefix;
    if (change > 0) peers_.insert(prefix);
    if (change < 0)
      if (auto it = peers_.find(prefix); it != peers_.end()) peers_.erase(it);
  }
  cv_.notify_all();
}

bool MatchCounter::matched_with(const ParticipantPrefix& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return peers_.count(prefix) > 0;
}

bool MatchCounter::wait_for(int n, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return current_.load() >= n; });
}

void Departures::left(const ParticipantPrefix& prefix) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    gone_.insert(prefix);
  }
  cv_.notify_all();
}

bool Departures::wait_for(const ParticipantPrefix& prefix, std::chrono::milliseconds timeout,
                          const std::function<bool()>& give_up) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!gone_.count(prefix)) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || (give_up && give_up())) return false;
    cv_.wait_for(lock, std::min<std::chrono::steady_clock::duration>(deadline - now, std::chrono::milliseconds(100)));
  }
  return true;
}

std::size_t Departures::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return gone_.size();
}

// The factory is process-wide: load the profiles once, however many nodes a process makes.
void load_profiles() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] {
    const std::string file = profiles_file();
    if (!fs::exists(file)) {
      error = "the DDS profiles file " + file + " does not exist (set HERD_PROFILES)";
      return;
    }
    if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
        ReturnCode_t::RETCODE_OK)
      error = "the DDS profiles file " + file + " could not be loaded";
    else
      spdlog::debug("DDS profiles loaded from {}", file);
  });
  if (!error.empty()) throw DdsError(error);
}

namespace {
// Notes the participants that leave, and keeps the fault transport's table of who is who on the
// wire when there is one (`peers`).
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  DiscoveryListener(std::shared_ptr<PeerRegistry> peers, Departures& departures)
      : peers_(std::move(peers)), departures_(departures) {}
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const bool here = info.status == Status::DISCOVERED_PARTICIPANT || info.status == Status::CHANGED_QOS_PARTICIPANT;
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT)
      departures_.left(info.info.m_guid.guidPrefix);
    if (!peers_) return;
    GuidPrefix prefix;
    std::copy(std::begin(info.info.m_guid.guidPrefix.value), std::end(info.info.m_guid.guidPrefix.value),
              prefix.begin());
    if (here)
      peers_->add(prefix, Node::process_of(info.info.m_participantName.to_string()));
    else
      peers_->remove(prefix);
  }

 private:
  std::shared_ptr<PeerRegistry> peers_;
  Departures& departures_;
};

/// Wraps every UDPv4 transport of the participant in the fault transport.
void install_fault_transport(fdds::DomainParticipantQos& qos, const NodeOptions& options,
                             std::shared_ptr<PeerRegistry> peers) {
  namespace fr = eprosima::fastdds::rtps;
  auto& transports = qos.transport().user_transports;
  std::vector<std::shared_ptr<fr::TransportDescriptorInterface>> wrapped;
  for (const auto& t : transports)
    if (std::dynamic_pointer_cast<fr::UDPv4TransportDescriptor>(t)) wrapped.push_back(t);
  if (wrapped.empty()) wrapped.push_back(std::make_shared<fr::UDPv4TransportDescriptor>());
  transports.clear();
  for (auto& low : wrapped)
    transports.push_back(std::make_shared<FaultTransportDescriptor>(low, *options.faults, options.process, peers,
                                                                    std::make_shared<FaultCounters>()));
  qos.transport().use_builtin_transports = false;
}

/// SIMPLE participant discovery, endpoints from the file: no endpoint announcements at all.
void use_static_endpoints(fdds::DomainParticipantQos& qos, const NodeOptions& options) {
  if (options.static_endpoints.empty())
    throw DdsError("static discovery needs the static endpoint file (--static-endpoints)");
  if (!fs::exists(options.static_endpoints))
    throw DdsError("the static endpoint file " + options.static_endpoints + " does not exist");
  if (!options.keys.empty()) throw DdsError("static discovery does not work with DDS Security");
  auto& d = qos.wire_protocol().builtin.discovery_config;
  d.use_SIMPLE_EndpointDiscoveryProtocol = false;
  d.use_STATIC_EndpointDiscoveryProtocol = true;
  d.static_edp_xml_config(("file://" + fs::absolute(options.static_endpoints).string()).c_str());
  // "EDS_WA_16" instead of "eProsimaEDPStatic_Writer_ALIVE_ID_16": the world announces some
  // 400 endpoints of a 100-sheep run in its participant announcement.
  qos.properties().properties().emplace_back("dds.discovery.static_edp.exchange_format", "v1_Reduced");
}

/// Participant discovery as a unicast star: no multicast locator at all (an explicit unicast
/// metatraffic locator keeps Fast DDS from adding its default multicast one). The hub listens at
/// its locator; every other participant listens on a port of its own on every interface and
/// sends its announcements to the hub alone, so participant discovery grows with N, not N^2.
void use_star(fdds::DomainParticipantQos& qos, const NodeOptions& options) {
  using eprosima::fastrtps::rtps::IPLocator;
  const auto hub = udp_locator(options.hub, "the hub (--hub)");
  auto& b = qos.wire_protocol().builtin;
  b.metatrafficMulticastLocatorList.clear();
  b.metatrafficUnicastLocatorList.clear();
  b.initialPeersList.clear();
  if (options.is_hub) {
    b.metatrafficUnicastLocatorList.push_back(hub);
    return;
  }
  eprosima::fastrtps::rtps::Locator_t own;  // any address, port 0: Fast DDS's port for this participant
  own.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(own, "0.0.0.0");
  b.metatrafficUnicastLocatorList.push_back(own);
  b.initialPeersList.push_back(hub);
}

/// A client of the server at options.discovery_server, set here rather than by
/// ROS_DISCOVERY_SERVER in the environment (which Fast DDS reads for every SIMPLE participant).
void use_discovery_server(fdds::DomainParticipantQos& qos, const NodeOptions& options) {
  auto& d = qos.wire_protocol().builtin.discovery_config;
  d.m_DiscoveryServers.clear();
  if (!eprosima::fastdds::rtps::load_environment_server_info(options.discovery_server, d.m_DiscoveryServers) ||
      d.m_DiscoveryServers.empty())
    throw DdsError("discovery server '" + options.discovery_server + "' is not ADDRESS:PORT");
  d.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
}

/// Discovery beyond the profile: static endpoints, the star, a server. Throws DdsError.
void use_discovery(fdds::DomainParticipantQos& qos, const NodeOptions& options) {
  if (options.discovery == kDiscoveryStatic) use_static_endpoints(qos, options);
  else if (options.discovery != kDiscoverySimple)
    throw DdsError("discovery '" + options.discovery + "' is neither " + kDiscoverySimple + " nor " + kDiscoveryStatic);
  if (!options.hub.empty() && !options.discovery_server.empty())
    throw DdsError("a participant discovers through a hub or through a discovery server, not both");
  if (!options.hub.empty()) use_star(qos, options);
  if (!options.discovery_server.empty()) use_discovery_server(qos, options);
}

}  // namespace

std::string writer_profile_on(const std::string& transport, const std::string& profile) {
  const auto dot = profile.find('.');
  if (transport != kTransportShm || dot == std::string::npos) return profile;
  load_profiles();
  const std::string shm = profile.substr(0, dot) + ".shm" + profile.substr(dot);
  namespace xp = eprosima::fastrtps::xmlparser;
  eprosima::fastrtps::PublisherAttributes probe;
  return xp::XMLProfileManager::fillPublisherAttributes(shm, probe, false) == xp::XMLP_ret::XML_OK ? shm : profile;
}

eprosima::fastrtps::rtps::Locator_t udp_locator(const std::string& address_port, const std::string& what) {
  using eprosima::fastrtps::rtps::IPLocator;
  const auto colon = address_port.rfind(':');
  eprosima::fastrtps::rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  const std::string port = colon == std::string::npos ? "" : address_port.substr(colon + 1);
  char* end = nullptr;
  const long p = port.empty() ? 0 : std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 1 || p > 65535 || colon == 0)
    throw DdsError(what + ": '" + address_port + "' is not HOST:PORT (e.g. 127.0.0.1:7410 or world:7410)");
  // A host name is resolved once, here, as Fast DDS does for an address in its XML profiles and
  // in ROS_DISCOVERY_SERVER: a locator holds an address only (compose service, k8s Service).
  std::string host = address_port.substr(0, colon);
  if (!IPLocator::isIPv4(host)) {
    const auto found = IPLocator::resolveNameDNS(host).first;
    if (found.empty()) throw DdsError(what + ": '" + address_port + "': host '" + host + "' has no IPv4 address");
    host = *found.begin();
  }
  if (!IPLocator::setIPv4(l, host))
    throw DdsError(what + ": '" + address_port + "' is not HOST:PORT (e.g. 127.0.0.1:7410 or world:7410)");
  l.port = static_cast<std::uint32_t>(p);
  return l;
}

std::string Node::process_of(const std::string& participant_name) {
  const std::string prefix = "herd-";
  return participant_name.rfind(prefix, 0) == 0 ? participant_name.substr(prefix.size()) : participant_name;
}

Node::Node(int domain, const std::string& name, const NodeOptions& options) : options_(options) {
  load_profiles();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (options_.transport != kTransportUdp && options_.transport != kTransportShm)
    throw DdsError("transport '" + options_.transport + "' is neither " + kTransportUdp + " nor " + kTransportShm);
  // The fault transport wraps UDP; links in simulated time need none (the world models them).
  const bool wire = options_.faults && has_wire_faults(*options_.faults);
  if (wire) options_.transport = kTransportUdp;
  const std::string& profile = options_.transport == kTransportShm ? kParticipantProfileShm : kParticipantProfile;
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("profile '" + profile + "' is missing from " + profiles_file());
  qos.name(name);
  use_discovery(qos, options_);
  if (!options_.keys.empty()) add_security(qos, identity_files(options_.keys, options_.process));
  std::shared_ptr<PeerRegistry> peers;
  if (wire) {
    peers = std::make_shared<PeerRegistry>();
    install_fault_transport(qos, options_, peers);
  }
  discovery_ = std::make_unique<DiscoveryListener>(peers, departures_);
  participant_ = factory->create_participant(domain, qos, discovery_.get(), fdds::StatusMask::none());
  if (!participant_) throw DdsError("cannot create a DDS participant on domain " + std::to_string(domain));
  // A constructor that throws runs no destructor: whatever fails from here on must not leave a
  // participant announcing itself on the domain for the rest of the process.
  try {
    open_entities();
  } catch (...) {
    close();
    throw;
  }
}

void Node::open_entities() {
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create a DDS publisher/subscriber");
  fdds::DataWriterQos probe;
  if (publisher_->get_datawriter_qos_from_profile(per_tick(kObservationWriter), probe) != ReturnCode_t::RETCODE_OK)
    throw DdsError("QoS set '" + options_.qos + "' is not in " + profiles_file() + " (no profile '" +
                   per_tick(kObservationWriter) + "')");
}

Node::~Node() { close(); }

namespace {

/// Fast DDS 2.9.1's delete_contained_entities() deletes the statistics writers but leaves them
/// in the statistics listener, which the receive threads go on calling until the participant is
/// disabled: a write on a deleted writer, seen here as an abort at exit (fixed upstream in
/// eProsima/Fast-DDS#4891). Disabling each statistics writer first takes it out of the listener.
/// Fast DDS's narrow() is a static_cast to a class derived from the participant's own, one that
/// adds functions only; UBSan's vptr check calls a call through it mistyped, as it strictly is.
__attribute__((no_sanitize("vptr"))) void disable_statistics_writers(fdds::DomainParticipant* participant) {
  namespace stats = eprosima::fastdds::statistics;
  auto* statistics = stats::dds::DomainParticipant::narrow(participant);
  if (!statistics || !participant->is_enabled()) return;  // not enabled: no statistics publisher
  for (const char* topic :
       {stats::HISTORY_LATENCY_TOPIC, stats::NETWORK_LATENCY_TOPIC, stats::PUBLICATION_THROUGHPUT_TOPIC,
        stats::SUBSCRIPTION_THROUGHPUT_TOPIC, stats::RTPS_SENT_TOPIC, stats::RTPS_LOST_TOPIC,
        stats::RESENT_DATAS_TOPIC, stats::HEARTBEAT_COUNT_TOPIC, stats::ACKNACK_COUNT_TOPIC,
        stats::NACKFRAG_COUNT_TOPIC, stats::GAP_COUNT_TOPIC, stats::DATA_COUNT_TOPIC, stats::PDP_PACKETS_TOPIC,
        stats::EDP_PACKETS_TOPIC, stats::DISCOVERY_TOPIC, stats::SAMPLE_DATAS_TOPIC, stats::PHYSICAL_DATA_TOPIC})
    statistics->disable_statistics_datawriter(topic);
}

}  // namespace

bool Node::close() {
  if (!participant_) return true;
  const std::string name = participant_->get_qos().name().to_string();
  disable_statistics_writers(participant_);
  if (const ReturnCode_t rc = participant_->delete_contained_entities(); rc != ReturnCode_t::RETCODE_OK) {
    // A reader with samples still on loan, say. The entities stay, with no listener of ours.
    spdlog::error("DDS participant {}: deleting its writers and readers failed ({}); it stays, its listeners "
                  "detached", name, return_code_name(rc()));
    detach_listeners();
    return false;
  }
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
  writers_.clear();
  readers_.clear();
  if (const ReturnCode_t rc = fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
      rc != ReturnCode_t::RETCODE_OK) {
    spdlog::error("DDS participant {}: deleting it failed ({}); it stays, its listener detached", name,
                  return_code_name(rc()));
    participant_->set_listener(nullptr);
    return false;
  }
  participant_ = nullptr;
  return true;
}

void Node::detach_listeners() {
  // Only what the participant still holds: a failure half-way may have deleted some entities.
  for (const auto& [w, handle] : writers_)
    if (participant_->contains_entity(handle)) w->set_listener(nullptr);
  for (const auto& [r, handle] : readers_)
    if (participant_->contains_entity(handle)) r->set_listener(nullptr);
  participant_->set_listener(nullptr);
}

fdds::Topic* Node::topic(const std::string& name, fdds::TypeSupport type) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (!participant_->find_type(type.get_type_name())) type.register_type(participant_);
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

void Node::set_user_id(fdds::Topic* t, bool writer, int16_t& user_defined_id) const {
  const int id = endpoint_user_id(t->get_name(), writer);
  if (id == 0)
    throw DdsError("topic " + t->get_name() + " is not in the topic table (topics.hpp): static discovery " +
                   "cannot declare its " + (writer ? "writers" : "readers"));
  user_defined_id = static_cast<int16_t>(id);
}

fdds::DataWriter* Node::make_writer(fdds::Topic* t, const std::string& asked,
                                    fdds::DataWriterListener* l) {
  const std::string profile = writer_profile_on(options_.transport, asked);
  fdds::DataWriter* w = nullptr;
  if (options_.discovery == kDiscoveryStatic) {
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw DdsError("no writer profile '" + profile + "' in " + profiles_file());
    set_user_id(t, true, qos.endpoint().user_defined_id);
    w = publisher_->create_datawriter(t, qos, l);
  } else {
    w = publisher_->create_datawriter_with_profile(t, profile, l);
  }
  if (!w) throw DdsError("cannot create a writer on " + t->get_name() + " with profile '" + profile + "'");
  return w;
}

fdds::DataReader* Node::make_reader(fdds::Topic* t, const std::string& profile,
                                    fdds::DataReaderListener* l) {
  fdds::DataReader* r = nullptr;
  if (options_.discovery == kDiscoveryStatic) {
    fdds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw DdsError("no reader profile '" + profile + "' in " + profiles_file());
    set_user_id(t, false, qos.endpoint().user_defined_id);
    r = subscriber_->create_datareader(t, qos, l);
  } else {
    r = subscriber_->create_datareader_with_profile(t, profile, l);
  }
  if (!r) throw DdsError("cannot create a reader on " + t->get_name() + " with profile '" + profile + "'");
  return r;
}

}  // namespace herd::dds
