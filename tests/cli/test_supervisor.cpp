// The supervisor with real short-lived children: every exit seen once, usage kept across restarts.
#include "supervisor.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

// close_range as an old kernel (ENOSYS) or a seccomp filter that does not know it (EPERM) gives
// it, on demand: this executable's definition wins over libc's for herd_cli, a static library.
// Called between fork and exec: only async-signal-safe work here.
namespace {
std::atomic<bool> g_refuse_close_range{false};
}  // namespace

extern "C" int close_range(unsigned int first, unsigned int last, int flags) noexcept {
  if (g_refuse_close_range) {
    errno = ENOSYS;
    return -1;
  }
  return static_cast<int>(syscall(SYS_close_range, first, last, flags));
}

namespace herd::cli {
namespace {

Child shell(const std::string& name, const std::string& script) { return {name, {"/bin/sh", "-c", script}, "", {}}; }

TEST(Supervisor, ReapsAChildThatEndsWithItsStatus) {
  Supervisor sup;
  sup.start(shell("a", "exit 4"));
  ASSERT_TRUE(sup.wait_all(5000));
  EXPECT_EQ(exit_code_of(sup.children().at("a").status), 4);
  EXPECT_FALSE(exited_cleanly(sup.children().at("a").status));
}

// herd run's loop learns of every end from reap(); the fault scheduler's wait_ended and the final
// wait_all reap too, and what they reap must still reach the loop.
TEST(Supervisor, LosesNoExitAmongManyShortLivedChildren) {
  constexpr int kChildren = 60;
  Supervisor sup;
  std::map<std::string, int> seen;
  for (int k = 0; k < kChildren; ++k) {
    sup.start(shell("c" + std::to_string(k), "exit " + std::to_string(k % 7)));
    if (k % 10 == 9) sup.wait_ended("c" + std::to_string(k - 5), 2000);
    if (k % 20 == 19)
      for (const Child& c : sup.reap()) ++seen[c.name];
  }
  ASSERT_TRUE(sup.wait_all(10000));
  for (const Child& c : sup.reap()) {
    ++seen[c.name];
    EXPECT_EQ(exit_code_of(c.status), std::stoi(c.name.substr(1)) % 7) << c.name;
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kChildren));
  for (const auto& [name, n] : seen) EXPECT_EQ(n, 1) << name << " reported " << n << " times";
  EXPECT_TRUE(sup.reap().empty());
}

// Something else in the process reaped the child (a waitpid of its own, SIGCHLD ignored): wait4
// gives ECHILD. The supervisor must stop waiting for it and say that its status is unknown.
TEST(Supervisor, AChildReapedElsewhereEndsTheWaitWithItsStatusUnknown) {
  Supervisor sup;
  sup.start(shell("a", "exit 0"));
  const pid_t pid = sup.children().at("a").pid;
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);  // behind the supervisor's back
  EXPECT_TRUE(sup.wait_all(3000)) << "still waiting for a child that is gone";
  const std::vector<Child> ended = sup.reap();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_FALSE(exited_cleanly(ended[0].status)) << "a status 0 made up for a child whose status is unknown";
  EXPECT_NE(describe_status(ended[0]).find("unknown"), std::string::npos) << describe_status(ended[0]);
  EXPECT_NE(describe_status(ended[0]).find(std::strerror(ECHILD)), std::string::npos) << describe_status(ended[0]);
}

// SIGCHLD ignored, as a shell or wrapper may leave it: the kernel would reap every child at once.
// The supervisor takes it back to the default, and reads the status.
TEST(Supervisor, ReadsTheStatusAlsoWhenItWasStartedWithSigchldIgnored) {
  signal(SIGCHLD, SIG_IGN);
  Supervisor sup;
  sup.start(shell("a", "exit 4"));
  ASSERT_TRUE(sup.wait_all(3000));
  EXPECT_EQ(exit_code_of(sup.children().at("a").status), 4) << describe_status(sup.children().at("a"));
  signal(SIGCHLD, SIG_DFL);
}

// A descriptor of the supervisor's without O_CLOEXEC reaches no child, also where close_range is
// refused: the child closes them one by one instead.
TEST(Supervisor, AChildInheritsNoDescriptorAlsoWhereCloseRangeIsRefused) {
  const int fd = open("/dev/null", O_RDONLY);  // no O_CLOEXEC on purpose
  ASSERT_GE(fd, 3);
  const std::string check = "[ -e /proc/self/fd/" + std::to_string(fd) + " ] && exit 1; exit 0";
  for (const bool refuse : {false, true}) {
    g_refuse_close_range = refuse;
    Supervisor sup;
    sup.start(shell("fds", check));
    ASSERT_TRUE(sup.wait_all(10000));
    EXPECT_TRUE(exited_cleanly(sup.children().at("fds").status))
        << "descriptor " << fd << " reached the child" << (refuse ? " (close_range refused)" : "");
  }
  g_refuse_close_range = false;
  close(fd);
}

TEST(Supervisor, ARestartedChildKeepsTheUsageOfItsEarlierIncarnation) {
  Supervisor sup;
  sup.start(shell("busy", "i=0; while [ $i -lt 300000 ]; do i=$((i+1)); done"));
  ASSERT_TRUE(sup.wait_all(60000));
  const double first = sup.children().at("busy").cpu_s;
  ASSERT_GT(first, 0.0);
  sup.start(shell("busy", "exit 0"));
  ASSERT_TRUE(sup.wait_all(5000));
  EXPECT_GE(sup.children().at("busy").cpu_s, first);
  EXPECT_EQ(sup.children().at("busy").starts, 2);
}

TEST(Supervisor, RefusesToStartANameWhoseProcessStillRuns) {
  Supervisor sup;
  sup.start(shell("slow", "sleep 5"));
  EXPECT_THROW(sup.start(shell("slow", "exit 0")), std::runtime_error);
  sup.stop_all(2000);
}

TEST(Supervisor, AChildThatCannotBeExecutedSaysWhyInItsLogAndExits127) {
  const std::filesystem::path log =
      std::filesystem::temp_directory_path() / ("herd_cli_exec-" + std::to_string(getpid()) + ".log");
  Supervisor sup;
  sup.start({"missing", {"/nonexistent/herd-world"}, log.string(), {}});
  ASSERT_TRUE(sup.wait_all(5000));
  EXPECT_EQ(exit_code_of(sup.children().at("missing").status), 127);
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_EQ(text.str(), "cannot start /nonexistent/herd-world: No such file or directory\n");
  std::filesystem::remove(log);
}

TEST(Supervisor, AChildGetsExactlyTheEnvironmentItIsGiven) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("herd_cli_env-" + std::to_string(getpid()) + ".txt");
  Supervisor sup;
  Child c{"env", {"/usr/bin/env"}, out.string(), {"HERD_TEST_ONLY=1"}};
  sup.start(c);
  ASSERT_TRUE(sup.wait_all(5000));
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  EXPECT_EQ(text.str(), "HERD_TEST_ONLY=1\n");
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace herd::cli
