// Topic names and agent names: the one place that spells them.
#pragma once

#include <string>

namespace herd::dds {

inline const std::string kScenarioTopic = "herd/scenario";
inline const std::string kControlTopic = "herd/control";
inline const std::string kSheepdogStatusTopic = "herd/status/sheepdog";

/// "sheep-3", or "sheepdog" for id 0.
inline std::string agent_name(int id) { return id == 0 ? "sheepdog" : "sheep-" + std::to_string(id); }
inline std::string observation_topic(int id) { return "herd/obs/" + agent_name(id); }
inline std::string command_topic(int id) { return "herd/cmd/" + agent_name(id); }

/// Command.tick of a hello: the agent is matched and ready for tick 0.
constexpr unsigned long long kHelloTick = ~0ULL;

// Profile names in config/herd_profiles.xml.
inline const std::string kParticipantProfile = "herd_participant";
inline const std::string kDurableWriter = "durable_writer";
inline const std::string kDurableReader = "durable_reader";
inline const std::string kObservationWriter = "observation_writer";
inline const std::string kObservationReader = "observation_reader";
inline const std::string kCommandWriter = "command_writer";
inline const std::string kCommandReader = "command_reader";

}  // namespace herd::dds
