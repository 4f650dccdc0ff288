// Starts the world and agent processes, watches them, and leaves none behind.
#include "supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace herd::cli {

double cpu_seconds(const struct rusage& u) {
  return u.ru_utime.tv_sec + u.ru_utime.tv_usec / 1e6 + u.ru_stime.tv_sec + u.ru_stime.tv_usec / 1e6;
}

std::string describe_status(const Child& c) { return c.wait_error.empty() ? describe_status(c.status) : c.wait_error; }

std::string describe_status(int s) {
  if (WIFEXITED(s)) return "exit status " + std::to_string(WEXITSTATUS(s));
  if (WIFSIGNALED(s))
    return "killed by signal " + std::to_string(WTERMSIG(s)) + " (" + strsignal(WTERMSIG(s)) + ")";
  return "ended (status " + std::to_string(s) + ")";
}

int exit_code_of(int s) {
  if (WIFEXITED(s)) return WEXITSTATUS(s);
  if (WIFSIGNALED(s)) return 128 + WTERMSIG(s);
  return 128;
}

bool exited_cleanly(int s) { return WIFEXITED(s) && WEXITSTATUS(s) == 0; }

namespace {

// Between fork and exec in a child of a multithreaded parent only async-signal-safe calls are
// allowed: no stdio, no allocation. The message is put together before the fork.
[[noreturn]] void exec_child(char* const* argv, char* const* envp, const char* log_file, const char* failed,
                             std::size_t failed_len, pid_t parent, long max_fd) {
  // A supervisor killed with SIGKILL cannot clean up: make the kernel do it.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);
  signal(SIGINT, SIG_IGN);  // Ctrl-C reaches the whole terminal group; the supervisor decides.
  if (log_file) {
    const int fd = open(log_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
  }
  // Nothing of the supervisor's own (the discovery server's sockets, the viewer's port, the
  // domain lock) may outlive it in a child. Kernels before 5.9 (ENOSYS) and seccomp filters
  // that do not know close_range (EPERM) refuse it: then one by one, up to the soft limit of
  // open descriptors, read before the fork (a new descriptor is always below it).
  if (close_range(3, ~0U, 0) != 0)
    for (long fd = 3; fd < max_fd; ++fd) close(static_cast<int>(fd));
  if (envp)
    execve(argv[0], argv, envp);
  else
    execv(argv[0], argv);
  const int err = errno;
  ssize_t ignored = write(STDERR_FILENO, failed, failed_len);
  const char* why = strerrordesc_np(err);  // a constant table, unlike strerror
  if (why) ignored = write(STDERR_FILENO, why, std::strlen(why));
  ignored = write(STDERR_FILENO, "\n", 1);
  (void)ignored;
  _exit(127);
}

// The soft limit of open descriptors (RLIMIT_NOFILE), read before the fork.
long open_fd_limit() {
  struct rlimit limit {};
  constexpr long kMost = 1 << 20;  // "unlimited" or huge: a million close calls take ~0.1 s
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return kMost;
  return std::min(static_cast<long>(limit.rlim_cur), kMost);
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (auto& a : strings) p.push_back(a.data());
  p.push_back(nullptr);
  return p;
}

}  // namespace

void Supervisor::start(Child child) {
  const auto before = children_.find(child.name);
  if (before != children_.end() && before->second.running)
    throw std::runtime_error("cannot start " + child.name + ": its previous process (pid " +
                             std::to_string(before->second.pid) + ") still runs");
  if (child.argv.empty()) throw std::runtime_error("cannot start " + child.name + ": no executable");
  std::vector<char*> argv = pointers(child.argv);
  std::vector<char*> envp = pointers(child.env);
  const std::string failed = "cannot start " + child.argv[0] + ": ";
  // With SIGCHLD ignored (inherited from whoever started herd) the kernel reaps every child at
  // once and no exit status is left to read: the supervisor needs them.
  struct sigaction chld {};
  if (sigaction(SIGCHLD, nullptr, &chld) == 0 && chld.sa_handler == SIG_IGN) signal(SIGCHLD, SIG_DFL);
  const pid_t parent = getpid();
  const long max_fd = open_fd_limit();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0)
    exec_child(argv.data(), child.env.empty() ? nullptr : envp.data(),
               child.log_file.empty() ? nullptr : child.log_file.c_str(), failed.data(), failed.size(), parent,
               max_fd);
  if (before != children_.end()) {  // an earlier incarnation: its usage stays in the totals
    child.peak_rss_kb = before->second.peak_rss_kb;
    child.cpu_s = before->second.cpu_s;
    child.context_switches = before->second.context_switches;
    child.starts = before->second.starts;
  }
  child.pid = pid;
  child.running = true;
  ++child.starts;
  children_[child.name] = std::move(child);
}

void Supervisor::collect() {
  for (auto& [name, c] : children_) {
    if (!c.running) continue;
    int status = 0;
    struct rusage usage {};
    pid_t r = -1;
    while ((r = wait4(c.pid, &status, WNOHANG, &usage)) < 0 && errno == EINTR) {
    }
    if (r == 0) continue;  // still running
    c.running = false;
    if (r == c.pid) {
      c.status = status;
      c.peak_rss_kb = std::max(c.peak_rss_kb, static_cast<long>(usage.ru_maxrss));
      c.cpu_s += cpu_seconds(usage);
      c.context_switches += usage.ru_nvcsw + usage.ru_nivcsw;
    } else {
      // ECHILD: something else in this process reaped it (or SIGCHLD is ignored). It is gone, and
      // how it ended cannot be known: waiting on would wait forever.
      c.status = kStatusUnknown;
      c.wait_error = "its exit status is unknown: wait4(" + std::to_string(c.pid) + ") failed: " +
                     std::strerror(errno) + " (reaped elsewhere)";
    }
    unreported_.push_back(c);
  }
}

std::vector<Child> Supervisor::reap() {
  collect();
  std::vector<Child> ended;
  ended.swap(unreported_);
  return ended;
}

bool Supervisor::wait_ended(const std::string& name, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  auto it = children_.find(name);
  while (it != children_.end() && it->second.running && std::chrono::steady_clock::now() < deadline) {
    collect();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return it == children_.end() || !it->second.running;
}

namespace {
// Fields 14 and 15 of /proc/PID/stat (utime, stime) cover every thread; context switches are
// counted per thread, in /proc/PID/task/TID/status.
Supervisor::Usage usage_of(pid_t pid) {
  Supervisor::Usage u;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (std::getline(stat, line)) {
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    for (int k = 3; k <= 15 && rest >> field; ++k) {
      if (k == 14) utime = std::stoull(field);
      if (k == 15) stime = std::stoull(field);
    }
    u.cpu_s = double(utime + stime) / sysconf(_SC_CLK_TCK);
  }
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::ifstream status(task.path() / "status");
    while (std::getline(status, line))
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 || line.rfind("nonvoluntary_ctxt_switches:", 0) == 0)
        u.context_switches += std::stol(line.substr(line.find(':') + 1));
  }
  return u;
}
}  // namespace

Supervisor::Usage Supervisor::usage_now() const {
  Usage total;
  for (const auto& [name, c] : children_) {
    total.cpu_s += c.cpu_s;  // its ended incarnations
    total.context_switches += c.context_switches;
    if (!c.running) continue;
    const Usage u = usage_of(c.pid);
    total.cpu_s += u.cpu_s;
    total.context_switches += u.context_switches;
  }
  const Usage self = usage_of(getpid());
  total.cpu_s += self.cpu_s;
  total.context_switches += self.context_switches;
  return total;
}

bool Supervisor::any_running() const {
  for (const auto& [name, c] : children_)
    if (c.running) return true;
  return false;
}

bool Supervisor::wait_all(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (any_running() && std::chrono::steady_clock::now() < deadline) {
    collect();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  collect();
  return !any_running();
}

void Supervisor::stop_all(int grace_ms) {
  for (auto& [name, c] : children_)
    if (c.running) kill(c.pid, SIGTERM);
  if (wait_all(grace_ms)) return;
  for (auto& [name, c] : children_)
    if (c.running) kill(c.pid, SIGKILL);
  wait_all(2000);
}

}  // namespace herd::cli
