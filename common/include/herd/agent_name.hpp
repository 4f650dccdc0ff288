// The name of an agent by id: the process name in logs, fault plans, files and outputs.
#pragma once

#include <string>

namespace herd {

/// "sheep-3", or "sheepdog" for id 0.
inline std::string agent_name(int id) { return id == 0 ? "sheepdog" : "sheep-" + std::to_string(id); }

}  // namespace herd
