// Topic names and agent names: the one place that spells them.
#pragma once

#include "herd/agent_name.hpp"

#include <string>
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

/// Every topic name of a run with `sheep` sheep (ids 1..sheep), for checks and tools.
inline std::vector<std::string> all_topics(int sheep) {
  std::vector<std::string> t{kScenarioTopic, kControlTopic, kSheepdogStatusTopic, kClockTopic, kFaultNoticeTopic,
                             kHelloTopic, kStateTopic};
  for (int id = 0; id <= sheep; ++id) {
    t.push_back(observation_topic(id));
    t.push_back(command_topic(id));
  }
  return t;
}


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

}  // namespace herd::dds
