// Scenario values swept by key path (`sheepdog.speed: [1.0, 1.5]`): the path checked against the
// scenario's keys (herd/file_keys.hpp), each value applied to every scenario of the spec and checked.
#include "sweep.hpp"

#include "herd/file_keys.hpp"
#include "herd/scenario.hpp"
#include "herd/yaml_field.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace herd::cli {

namespace {

using yaml_field::Field;

/// Every `section.key` a scenario may hold below its top level.
std::vector<std::string> scenario_key_paths() {
  std::vector<std::string> out;
  for (const KeySection& s : scenario_key_sections()) {
    const std::string path = s.path;
    if (path.empty() || path.find('[') != std::string::npos) continue;
    for (const char* k : s.keys) out.push_back(path + "." + k);
  }
  return out;
}

void check_key_path(const Field& f, const std::string& key, const SweepSpec& spec) {
  const std::vector<std::string> known = scenario_key_paths();
  if (std::find(known.begin(), known.end(), key) == known.end()) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    f.fail("unknown scenario key path '" + key + "' (known: " + list + ")");
  }
  const auto clash = [&](const char* path, const char* axis, bool swept) {
    f.check(!(key == path && swept), std::string("both ") + path + " and the axis " + axis + ": sweep one of them");
  };
  clash("simulation.max_time", "max_time", !spec.max_time.empty());
  clash("simulation.mode", "mode", !spec.mode.empty());
  clash("sheepdog.strategy", "strategy", !spec.strategy.empty());
}

/// Each value as one line of flow-style YAML.
std::vector<std::string> value_texts(const YAML::Node& node, const Field& f) {
  std::vector<YAML::Node> items;
  if (node.IsSequence())
    for (const YAML::Node& n : node) items.push_back(n);
  else if (!node.IsNull())
    items.push_back(node);
  f.check(!items.empty(), "expected a value or a list of values, got none");
  f.check(!node.IsMap(), "expected a value or a list of values, got a map");
  std::vector<std::string> out;
  for (const YAML::Node& n : items) {
    YAML::Emitter e;
    e << YAML::Flow << n;
    const std::string text = e.c_str();
    f.check(std::find(out.begin(), out.end(), text) == out.end(), "duplicate value " + text);
    out.push_back(text);
  }
  return out;
}

/// Every value in every scenario of the spec: a value the scenario refuses is the spec's error.
void check_values(const Field& f, const SweepOverride& o, const SweepSpec& spec) {
  for (std::size_t k = 0; k < spec.scenarios.size(); ++k) {
    const std::string text = read_text_file(spec.scenarios[k]);
    for (const std::string& v : o.values) {
      try {
        build_scenario(parse_scenario(with_scenario_values(text, spec.scenarios[k], {{o.key, v}}), spec.scenarios[k]));
      } catch (const ScenarioError& e) {
        f.fail("value " + v + " in scenario " + spec.scenario_names[k] + ": " + e.field() + ": " + e.problem());
      }
    }
  }
}

}  // namespace

void parse_sweep_overrides(const YAML::Node& root, const std::string& path, SweepSpec& spec) {
  for (const auto& kv : root) {
    if (!kv.first.IsScalar() || kv.first.Scalar().find('.') == std::string::npos) continue;
    const std::string key = kv.first.Scalar();
    const Field f(kv.second, key, path);
    check_key_path(f, key, spec);
    SweepOverride o{key, value_texts(kv.second, f)};
    check_values(f, o, spec);
    spec.overrides.push_back(std::move(o));
  }
}

}  // namespace herd::cli
