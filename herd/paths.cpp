// Where `herd` finds its siblings and puts its outputs.
#include "paths.hpp"

#include <ctime>

namespace herd::cli {

namespace fs = std::filesystem;

fs::path exe_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

fs::path share_file(const std::string& name) { return exe_dir().parent_path() / "share" / "herd" / name; }

std::string default_out_dir(const std::string& name) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return (fs::path("runs") / (name + "-" + stamp)).string();
}

}  // namespace herd::cli
