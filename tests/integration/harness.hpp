// Starting and watching the project's real binaries from a test.
#pragma once

#include "herd/scenario.hpp"

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <string>
#include <vector>

namespace herd::test {

/// build/bin/<name>.
std::string bin(const std::string& name);
/// <source>/<relative>.
std::string source(const std::string& relative);
/// A fresh, empty directory under the build tree for one test.
std::string fresh_dir(const std::string& name);

struct Result {
  int exit_code = -1;   // -1: killed by a signal
  std::string output;   // stdout and stderr together
};

/// Runs argv to the end (killed after timeout_s) and returns its exit status and output.
Result run(const std::vector<std::string>& argv, double timeout_s = 240.0);

/// Starts argv in the background, output to `log_file`.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log_file);
/// Waits for a spawned process; its exit status, or -1 when it was killed or timed out.
int wait_for(pid_t pid, double timeout_s);

/// Waits until the file at `path` contains `text`; false after timeout_s.
bool wait_for_text(const std::string& path, const std::string& text, double timeout_s);

/// Pids of processes whose arguments include every one of `words` (an argument equal to a word,
/// or a path ending in /word).
std::vector<pid_t> find_processes(const std::vector<std::string>& words);

nlohmann::json read_json(const std::string& path);
/// Expects a DDS run's summary.json to say what run_local computes for `scenario` (lockstep: the
/// same ticks, distortion and c_F travel, exactly); `what` names the run in a failure.
void expect_matches_local_run(const nlohmann::json& summary, const Scenario& scenario, const std::string& what = "");
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);

}  // namespace herd::test
