// Runs with an agent of another program: `herd run --external NAME`, the agent started on the
// command line herd run prints for NAME, and the all-herd run to compare it with.
#include "external_run.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

namespace herd::test {

namespace {

/// The command herd run printed for `name` (a line "external NAME: COMMAND"; its log line says
/// the same further in), or "" after timeout_s.
std::string printed_command(const std::string& log, const std::string& name, double timeout_s) {
  const std::string tag = "external " + name + ": ";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  do {
    std::istringstream in(read_file(log));
    for (std::string line; std::getline(in, line);)
      if (line.rfind(tag, 0) == 0 && !in.eof()) return line.substr(tag.size());  // a whole line
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < deadline);
  return "";
}

/// The printed shell line with `agent` in place of herd's binary for `name`, `env` added.
std::string agent_line(const std::string& printed, const std::string& name, const std::vector<std::string>& agent,
                       const std::vector<std::string>& env) {
  const std::string binary = bin(name == "sheepdog" ? "herd-sheepdog" : "herd-sheep") + " ";
  const auto at = printed.find(binary);
  if (at == std::string::npos) return "";
  std::string replacement;
  for (const std::string& e : env) replacement += e + " ";
  for (const std::string& w : agent) replacement += w + " ";
  return printed.substr(0, at) + replacement + printed.substr(at + binary.size());
}

}  // namespace

ExternalRun run_external(const std::string& scenario, const std::string& name, int domain,
                         const std::vector<std::string>& agent, const std::string& dir,
                         const std::vector<std::string>& env, double timeout_s,
                         const std::vector<std::string>& herd_args) {
  ExternalRun r;
  r.dir = dir;
  const std::string herd_log = dir + ".herd.log", agent_log = dir + ".agent.log";
  // The child truncates its log only once it runs: a previous run's line must not be read first.
  std::remove(herd_log.c_str());
  std::remove(agent_log.c_str());
  std::vector<std::string> argv{bin("herd"), "run", scenario, "--mode", "lockstep", "--no-plot", "--domain",
                                std::to_string(domain), "--out", dir, "--external", name, "--startup-timeout", "60"};
  argv.insert(argv.end(), herd_args.begin(), herd_args.end());
  const pid_t herd = spawn(argv, herd_log);
  r.command = printed_command(herd_log, name, 60.0);
  const std::string line = agent_line(r.command, name, agent, env);
  if (line.empty()) {
    kill(herd, SIGINT);
  } else {
    const pid_t a = spawn({"/bin/bash", "-c", line}, agent_log);
    r.herd.exit_code = wait_for(herd, timeout_s);
    r.agent_exit = wait_for(a, 30.0);
    r.agent_log = read_file(agent_log);
  }
  if (line.empty()) r.herd.exit_code = wait_for(herd, 30.0);
  r.herd.output = read_file(herd_log);
  return r;
}

Result run_all_herd(const std::string& scenario, int domain, const std::string& dir) {
  return run({bin("herd"), "run", scenario, "--mode", "lockstep", "--no-plot", "--transport", "udp", "--domain",
              std::to_string(domain), "--out", dir});
}

int answered_ticks(const std::string& dir, const std::string& agent) {
  std::istringstream in(read_file(dir + "/latency.csv"));
  int n = 0;
  std::string line;
  std::getline(in, line);  // tick,agent,rtt_us,agent_us,status
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    if (f.size() >= 5 && f[1] == agent && f[4] == "ok" && std::stod(f[2]) > 0.0) ++n;
  }
  return n;
}

}  // namespace herd::test
