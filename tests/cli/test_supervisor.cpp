// The supervisor with real short-lived children: every exit seen once, usage kept across restarts.
#include "supervisor.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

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
