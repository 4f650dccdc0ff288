// One DDS participant built from the project's XML profiles, with typed writers and readers.
#include "herd/dds/node.hpp"

#include "herd/dds/topics.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace herd::dds {

namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

std::string profiles_file() {
  if (const char* env = std::getenv("HERD_PROFILES"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return (exe.parent_path().parent_path() / "share" / "herd" / "herd_profiles.xml").string();
}

void MatchCounter::update(int current) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = current;
  }
  cv_.notify_all();
}

bool MatchCounter::wait_for(int n, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return current_.load() >= n; });
}

namespace {
// The factory is process-wide: load the profiles once, however many nodes a process makes.
void load_profiles_once() {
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
}  // namespace

Node::Node(int domain, const std::string& name) {
  load_profiles_once();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("profile '" + kParticipantProfile + "' is missing from " + profiles_file());
  qos.name(name);
  participant_ = factory->create_participant(domain, qos);
  if (!participant_) throw DdsError("cannot create a DDS participant on domain " + std::to_string(domain));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create a DDS publisher/subscriber");
}

Node::~Node() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Node::topic(const std::string& name, fdds::TypeSupport type) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (!participant_->find_type(type.get_type_name())) type.register_type(participant_);
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

fdds::DataWriter* Node::make_writer(fdds::Topic* t, const std::string& profile,
                                    fdds::DataWriterListener* l) {
  fdds::DataWriter* w = publisher_->create_datawriter_with_profile(t, profile, l);
  if (!w) throw DdsError("cannot create a writer on " + t->get_name() + " with profile '" + profile + "'");
  return w;
}

fdds::DataReader* Node::make_reader(fdds::Topic* t, const std::string& profile,
                                    fdds::DataReaderListener* l) {
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(t, profile, l);
  if (!r) throw DdsError("cannot create a reader on " + t->get_name() + " with profile '" + profile + "'");
  return r;
}

}  // namespace herd::dds
