// `herd export`: checks the run directory with the viewer's loader, hands the run as JSON to the
// node script that writes MCAP with @mcap/core, and reports its outcome.
#include "export_command.hpp"

#include "../paths.hpp"
#include "../supervisor.hpp"

#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/run_files.hpp"
#include "herd/scenario.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {
/// The first executable `name` on $PATH, or empty.
std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "herd export: %s\n", message.c_str());
  return code;
}
}  // namespace

int export_run(const ExportOptions& o) {
  if (o.mcap.empty()) return fail(kExitBadInput, "--mcap FILE: required (the only output format)");
  const fs::path out = fs::absolute(o.mcap);
  if (!fs::is_directory(out.parent_path()))
    return fail(kExitBadInput, o.mcap + ": the directory " + out.parent_path().string() + " does not exist");
  std::string document;
  try {
    document = run_json(load_run_dir(o.run_dir)).dump();
  } catch (const ScenarioError& e) {
    return fail(kExitBadInput, e.what());
  }

  const fs::path script = share_file("export/mcap_export.mjs");
  const std::string node = on_path("node");
  if (node.empty()) return fail(kExitRuntime, "node is not on PATH: the MCAP writer is a node script (@mcap/core)");
  if (!fs::exists(script.parent_path() / "node_modules" / "@mcap" / "core"))
    return fail(kExitRuntime, (script.parent_path() / "node_modules").string() +
                                  ": missing: the build runs npm ci there (is npm installed?)");

  const fs::path input = fs::temp_directory_path() / ("herd-export-" + std::to_string(getpid()) + ".json");
  try {
    write_file_atomic(input.string(), document);
  } catch (const WriteError& e) {
    return fail(kExitRuntime, e.what());
  }
  Supervisor sup;
  int status = 0;
  try {
    sup.start({"mcap_export", {node, script.string(), "--in", input.string(), "--out", out.string(), "--rate",
                               std::to_string(o.rate_hz)}, "", {}});
    if (!sup.wait_all(600'000)) sup.stop_all(2000);
    status = sup.children().at("mcap_export").status;
  } catch (const std::exception& e) {
    fs::remove(input);
    return fail(kExitRuntime, e.what());
  }
  fs::remove(input);
  if (!exited_cleanly(status))
    return fail(kExitRuntime, "the MCAP writer failed (" + describe_status(status) + ")");
  return 0;
}

}  // namespace herd::cli
