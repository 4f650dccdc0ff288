// Topic names and agent names: the one place that spells them.
#pragma once

#include "herd/agent_name.hpp"

#include <string>
#include <utility>
#include <vector>

namespace herd::dds {

inline const std::string kScenarioTopic = "herd/scenario";
inline const std::string kControlTopic = "herd/control";
inline const std::string kSheepdogStatusTopic = "herd/status/sheepdog";
inline const std::string kClockTopic = "herd/clock";
inline const std::string kFaultNoticeTopic = "herd/faults";
// Hellos travel apart from the commands, so that a command's DDS sequence number depends on the
// tick alone (the fault transport keys its loss draws on it) and not on how many hellos it took.
inline const std::string kHelloTopic = "herd/hello";
// The whole state for observers (viewers, recorders), at a rate bounded in wall time; no agent reads it.
inline const std::string kStateTopic = "herd/state";

using herd::agent_name;  // "sheep-3", or "sheepdog" for id 0 (herd/agent_name.hpp)
/// "sheep_3", or "sheepdog": the agent's part of a topic name. DDS (and ROS 2) allow only letters,
/// digits, '_' and '/' in topic names; Cyclone DDS refuses "herd/obs/sheep-3".
inline std::string agent_topic_name(int id) { return id == 0 ? "sheepdog" : "sheep_" + std::to_string(id); }
inline std::string observation_topic(int id) { return "herd/obs/" + agent_topic_name(id); }
inline std::string command_topic(int id) { return "herd/cmd/" + agent_topic_name(id); }


// Profile names in config/herd_profiles.xml. The per-tick kinds (observation, command) exist once
// per QoS set: "<qos>.observation_writer", e.g. "reliable.observation_writer"; see Node::per_tick.
inline const std::string kParticipantProfile = "herd_participant";          // UDP only
inline const std::string kParticipantProfileShm = "herd_participant_shm";   // shared memory only
inline const std::string kDiscoveryServerProfile = "herd_discovery_server";
inline const std::string kTransportUdp = "udp";
inline const std::string kTransportShm = "shm";
inline const std::string kDurableWriter = "durable_writer";
inline const std::string kDurableReader = "durable_reader";
inline const std::string kObservationWriter = "observation_writer";
inline const std::string kObservationReader = "observation_reader";
inline const std::string kCommandWriter = "command_writer";
inline const std::string kCommandReader = "command_reader";
inline const std::string kDefaultQos = "reliable";
inline const std::string kClockWriter = "clock_writer";   // best effort, newest only
inline const std::string kClockReader = "clock_reader";
inline const std::string kNoticeWriter = "notice_writer";  // reliable, every notice kept
inline const std::string kNoticeReader = "notice_reader";
inline const std::string kStateWriter = "state_writer";    // best effort, newest only
inline const std::string kStateReader = "state_reader";
inline const std::string kDiscoverySimple = "simple";  // SIMPLE participant and endpoint discovery
inline const std::string kDiscoveryStatic = "static";  // SIMPLE participants, endpoints from a file

/// A topic every run has once (not one per agent): its IDL type and the profiles of its writers
/// and readers.
struct SharedTopic {
  std::string name;
  std::string type;  ///< IDL type name, as the generated PubSubType spells it
  std::string writer_profile;
  std::string reader_profile;
};

/// The one table of a run's topics: all_topics, run_endpoints (the static endpoint file) and the
/// user ids of Node's endpoints (endpoint_user_id) are made from it. A process that opens a topic
/// missing here fails under static endpoint discovery, and the tests say so.
inline const std::vector<SharedTopic>& shared_topics() {
  static const std::vector<SharedTopic> t{
      {kScenarioTopic, "herd::msg::ScenarioAnnouncement", kDurableWriter, kDurableReader},
      {kControlTopic, "herd::msg::RunControl", kDurableWriter, kDurableReader},
      {kSheepdogStatusTopic, "herd::msg::SheepdogStatus", kDurableWriter, kDurableReader},
      {kClockTopic, "herd::msg::Clock", kClockWriter, kClockReader},
      {kFaultNoticeTopic, "herd::msg::FaultNotice", kNoticeWriter, kNoticeReader},
      {kHelloTopic, "herd::msg::Hello", kNoticeWriter, kNoticeReader},
      {kStateTopic, "herd::msg::WorldState", kStateWriter, kStateReader},
  };
  return t;
}
inline const std::string kObservationType = "herd::msg::Observation";
inline const std::string kCommandType = "herd::msg::Command";

/// Every topic name of a run with `sheep` sheep (ids 1..sheep), for checks and tools.
inline std::vector<std::string> all_topics(int sheep) {
  std::vector<std::string> t;
  for (const SharedTopic& s : shared_topics()) t.push_back(s.name);
  for (int id = 0; id <= sheep; ++id) {
    t.push_back(observation_topic(id));
    t.push_back(command_topic(id));
  }
  return t;
}

/// Fast DDS takes an endpoint's user id as int16 and refuses ids <= 0 in the static file.
constexpr int kMaxUserId = 32767;
constexpr int kFirstAgentUserId = 16;  // after the shared topics' writer and reader ids

/// The agent id of a per-agent topic part ("sheepdog" 0, "sheep_3" 3); -1 for anything else.
inline int agent_of_topic_part(const std::string& part) {
  if (part == "sheepdog") return 0;
  const std::string prefix = "sheep_";
  if (part.rfind(prefix, 0) != 0 || part.size() == prefix.size() || part.size() > prefix.size() + 4) return -1;
  int id = 0;
  for (std::size_t i = prefix.size(); i < part.size(); ++i) {
    if (part[i] < '0' || part[i] > '9') return -1;
    id = 10 * id + (part[i] - '0');
  }
  return id > 0 && agent_topic_name(id) == part ? id : -1;
}

/// The user id of the writers (or readers) of `topic` in the static endpoint file and in Node
/// under static discovery: shared topic k has 2k+1 and 2k+2; agent i's observation topic
/// 16+4i, 17+4i, its command topic 18+4i, 19+4i. 0: the topic is not in the table.
inline int endpoint_user_id(const std::string& topic, bool writer) {
  const auto& shared = shared_topics();
  for (std::size_t k = 0; k < shared.size(); ++k)
    if (shared[k].name == topic) return static_cast<int>(2 * k + (writer ? 1 : 2));
  for (const auto& [prefix, offset] : {std::pair<std::string, int>{"herd/obs/", 0}, {"herd/cmd/", 2}}) {
    if (topic.rfind(prefix, 0) != 0) continue;
    const int id = agent_of_topic_part(topic.substr(prefix.size()));
    const int user_id = id < 0 ? 0 : kFirstAgentUserId + 4 * id + offset + (writer ? 0 : 1);
    return user_id <= kMaxUserId ? user_id : 0;
  }
  return 0;
}

/// One kind of endpoint of a run: the writers or the readers of one topic.
struct EndpointKind {
  std::string topic;
  std::string type;
  bool writer;
  std::string profile;  ///< a per-tick kind without its "<qos>." prefix
  bool per_tick;
  int user_id;
};

/// Every endpoint kind of a run with `sheep` sheep, in all_topics order, writer then reader.
inline std::vector<EndpointKind> run_endpoints(int sheep) {
  std::vector<EndpointKind> e;
  for (const SharedTopic& s : shared_topics()) {
    e.push_back({s.name, s.type, true, s.writer_profile, false, endpoint_user_id(s.name, true)});
    e.push_back({s.name, s.type, false, s.reader_profile, false, endpoint_user_id(s.name, false)});
  }
  for (int id = 0; id <= sheep; ++id) {
    const std::string obs = observation_topic(id), cmd = command_topic(id);
    e.push_back({obs, kObservationType, true, kObservationWriter, true, endpoint_user_id(obs, true)});
    e.push_back({obs, kObservationType, false, kObservationReader, true, endpoint_user_id(obs, false)});
    e.push_back({cmd, kCommandType, true, kCommandWriter, true, endpoint_user_id(cmd, true)});
    e.push_back({cmd, kCommandType, false, kCommandReader, true, endpoint_user_id(cmd, false)});
  }
  return e;
}

}  // namespace herd::dds
