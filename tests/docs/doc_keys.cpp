// Prints every key the scenario and fault-plan loaders accept, one "FILE_KIND PATH" a line, for the docs test.
#include "herd/file_keys.hpp"

#include <cstdio>
#include <string>

namespace {

void print(const char* kind, const std::vector<herd::KeySection>& sections) {
  for (const herd::KeySection& s : sections)
    for (const char* key : s.keys) {
      const std::string path = std::string(s.path).empty() ? key : std::string(s.path) + "." + key;
      std::printf("%s %s\n", kind, path.c_str());
    }
}

}  // namespace

int main() {
  print("scenario", herd::scenario_key_sections());
  print("faults", herd::fault_key_sections());
  return std::fflush(stdout) == 0 && !std::ferror(stdout) ? 0 : 3;
}
