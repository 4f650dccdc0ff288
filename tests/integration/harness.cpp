// Starting and watching the project's real binaries from a test.
#include "harness.hpp"

#include "herd/local_run.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace herd::test {

namespace fs = std::filesystem;

std::string bin(const std::string& name) { return std::string(HERD_BIN_DIR) + "/" + name; }
std::string source(const std::string& relative) { return std::string(HERD_SOURCE_DIR) + "/" + relative; }

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(HERD_BIN_DIR).parent_path() / "test-runs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log_file) {
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGTERM);
      std::this_thread::sleep_for(std::chrono::seconds(3));
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Result run(const std::vector<std::string>& argv, double timeout_s) {
  const std::string log = fs::temp_directory_path() / ("herd-test-" + std::to_string(getpid()) + ".log");
  Result r;
  r.exit_code = wait_for(spawn(argv, log), timeout_s);
  r.output = read_file(log);
  fs::remove(log);
  return r;
}

bool wait_for_text(const std::string& path, const std::string& text, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (read_file(path).find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

std::vector<pid_t> find_processes(const std::vector<std::string>& words) {
  std::vector<pid_t> found;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline");
    std::vector<std::string> args;
    for (std::string a; std::getline(in, a, '\0');) args.push_back(a);
    bool all = !args.empty();
    for (const auto& w : words) {
      bool hit = false;
      for (const auto& a : args)
        hit = hit || a == w || (a.size() > w.size() && a.compare(a.size() - w.size() - 1, w.size() + 1, "/" + w) == 0);
      all = all && hit;
    }
    if (all) found.push_back(std::stoi(name));
  }
  return found;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}

void expect_matches_local_run(const nlohmann::json& summary, const Scenario& scenario, const std::string& what) {
  const LocalRunResult local = run_local(scenario);
  EXPECT_EQ(summary["ticks"].get<std::uint64_t>(), local.ticks) << what;
  EXPECT_DOUBLE_EQ(summary["max_distortion"].get<double>(), local.metrics->max_distortion()) << what;
  EXPECT_DOUBLE_EQ(summary["cf_travel_m"].get<double>(), local.metrics->cf_travel_m()) << what;
  EXPECT_EQ(summary["state_digest"].get<std::string>(), local.state_digest) << what << ": not the same states bit for bit";
}

}  // namespace herd::test
