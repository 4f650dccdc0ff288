// `herd generate --sheep N ...`: writes a scenario that `herd check` accepts (herd/generator.hpp does the work).
#pragma once

#include <string>

namespace herd::cli {

struct GenerateArgs {
  int sheep = 0;
  std::string structure = "coleader";  ///< coleader | leader-follower
  std::string layout = "grid";         ///< grid | ring | random
  int obstacles = 0;
  std::string seed = "1";              ///< parsed by herd::parse_seed, which names --seed when it refuses
  std::string map = "baffles";         ///< baffles | cluttered
  std::string start = "open";          ///< open | wall | corner | anywhere (cluttered maps)
  std::string out;                     ///< empty: standard output
};

/// 0 written; 2 a refused option (one message naming it); 3 the file could not be written.
int generate(const GenerateArgs& args);

}  // namespace herd::cli
