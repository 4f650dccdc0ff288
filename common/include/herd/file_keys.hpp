// The keys scenario files and fault plans may hold, section by section: the loaders accept exactly these, and the docs test compares them with docs/scenario.md and docs/faults.md.
#pragma once

#include <string>
#include <vector>

namespace herd {

struct KeySection {
  const char* name;  ///< unique; what a loader asks file_keys() for
  const char* path;  ///< where the keys sit in the file, dotted ("" the top level, "[]" each element of a list)
  std::vector<const char*> keys;
};

/// Every map of a scenario file (its `faults:` section is in fault_key_sections()).
const std::vector<KeySection>& scenario_key_sections();

/// Every map of a fault plan: the `faults:` section of a scenario, or a fault file holding only it.
const std::vector<KeySection>& fault_key_sections();

/// The keys of the section called `name` in either list; std::logic_error for a name in neither.
const std::vector<const char*>& file_keys(const std::string& name);

}  // namespace herd
