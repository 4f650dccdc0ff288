// The one list of the keys a scenario file or a fault plan may hold (herd/file_keys.hpp).
#include "herd/file_keys.hpp"

#include <stdexcept>

namespace herd {

const std::vector<KeySection>& scenario_key_sections() {
  static const std::vector<KeySection> sections{
      {"scenario", "",
       {"name", "arena", "obstacles", "formation", "sheepdog", "goal", "control", "map", "simulation", "faults"}},
      {"arena", "arena", {"origin", "size"}},
      {"formation", "formation", {"sheep", "edges", "max_speed", "law"}},
      {"formation.sheep[]", "formation.sheep[]", {"id", "position", "max_speed"}},
      {"sheepdog", "sheepdog", {"position", "speed", "strategy"}},
      {"control", "control", {"eta", "eta_bar", "eps_d", "eps_f", "tol_position", "tol_waypoint"}},
      {"map", "map", {"margin"}},
      {"simulation", "simulation", {"dt", "max_time", "mode", "deadline_ms", "miss_policy", "checkpoint_s"}},
  };
  return sections;
}

const std::vector<KeySection>& fault_key_sections() {
  static const std::vector<KeySection> sections{
      {"fault_file", "", {"faults"}},
      {"faults", "faults", {"seed", "links", "crashes", "partitions"}},
      {"faults.links[]", "faults.links[]", {"from", "to", "loss", "delay_ms", "jitter_ms", "clock"}},
      {"loss.bernoulli", "faults.links[].loss", {"model", "p_loss"}},
      {"loss.gilbert_elliott", "faults.links[].loss", {"model", "p", "r", "loss_in_bad", "loss_in_good"}},
      {"faults.crashes[]", "faults.crashes[]", {"process", "at", "restart_after"}},
      {"faults.partitions[]", "faults.partitions[]", {"processes", "from", "to"}},
  };
  return sections;
}

const std::vector<const char*>& file_keys(const std::string& name) {
  for (const auto* list : {&scenario_key_sections(), &fault_key_sections()})
    for (const KeySection& s : *list)
      if (name == s.name) return s.keys;
  throw std::logic_error("file_keys: no section '" + name + "'");
}

}  // namespace herd
