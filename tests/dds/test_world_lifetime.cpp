// A world whose constructor throws after its readers exist, while another process floods one of
// them: every member a DDS callback reaches must outlive the participant (world_app.hpp's member
// order). Run under AddressSanitizer (scripts/sanitize.sh), the old order is a heap-use-after-free
// in CommandGate::hello; without ASan such a use may go unseen. Domain 177.
#include "world_app.hpp"

#include "herd/checkpoint.hpp"
#include "herd/run_recorder.hpp"
#include "herd/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace herd::world {
namespace {

namespace fs = std::filesystem;

constexpr int kDomain = 177;
const std::string kRunId = "lifetime-test";

// A run directory to resume whose restore fails only after recounting latency.csv (long enough
// for the flood to reach the world's hello reader): summary.json, which a resume removes, is a
// directory that is not empty.
Checkpoint failing_resume(const fs::path& dir, const Scenario& s) {
  fs::remove_all(dir);
  { RunRecorder(dir.string(), s).close(); }
  {
    std::ofstream latency(dir / "latency.csv", std::ios::app);
    for (int tick = 0; tick < 600000; ++tick) latency << tick << ",sheep-1,100.0,50.0,ok\n";
  }
  fs::create_directories(dir / "summary.json" / "not-empty");
  const int agents = static_cast<int>(s.formation.ids.size()) + 1;
  Checkpoint c;
  c.scenario = s.def.name;
  c.run_id = kRunId;
  c.mode = "lockstep";
  c.positions.assign(agents, Vec2(0.0, 0.0));
  c.velocities.assign(agents, Vec2(0.0, 0.0));
  c.ledger.agents.assign(agents, AgentRecord{});
  c.in_contact.assign(agents, false);
  c.claims_refused.assign(agents, 0);
  c.trajectory_bytes = fs::file_size(dir / "trajectory.csv");
  c.latency_bytes = fs::file_size(dir / "latency.csv");
  return c;
}

pid_t start_flood() {
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // a test that dies (an ASan report) leaves no flood behind
    const std::string domain = std::to_string(kDomain);
    execl(HERD_HELLO_FLOOD, HERD_HELLO_FLOOD, domain.c_str(), kRunId.c_str(), "1", static_cast<char*>(nullptr));
    std::perror("exec herd-test-hello-flood");
    _exit(127);
  }
  return pid;
}

TEST(WorldLifetime, AConstructorThatThrowsWhileAReaderIsFloodedUsesNoMemberAfterItDies) {
  setenv("HERD_PROFILES", HERD_PROFILES_FILE, 0);
  const std::string path = std::string(HERD_SOURCE_DIR) + "/scenarios/open_field.yaml";
  const Scenario s = load_scenario(path);
  const fs::path dir = fs::path(HERD_TEST_RUNS) / "world-lifetime";
  const pid_t flood = start_flood();
  ASSERT_GT(flood, 0);
  for (int attempt = 0; attempt < 3; ++attempt) {
    WorldOptions options;
    options.out_dir = dir.string();
    options.domain = kDomain;
    options.run_id = kRunId;
    options.resume = failing_resume(dir, s);
    EXPECT_THROW(WorldApp(s, read_text_file(path), options), fs::filesystem_error) << "attempt " << attempt;
  }
  kill(flood, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(flood, &status, 0), flood);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the flood never matched a world: the test's premise does not hold";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace herd::world
