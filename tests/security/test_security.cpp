// DDS Security end to end (label `security`): real processes, real Fast DDS builtin plugins.
// Outsiders without credentials get nothing and change nothing; a process holding sheep 4's
// identity cannot read what sheep 4 may not sense nor command another body; a secure lockstep
// run is the plain one, byte for byte; bad credentials are refused by name.
#include "security_harness.hpp"

#include "herd/dds/keystore.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <filesystem>
#include <thread>

namespace herd::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kOpenField = source("scenarios/open_field.yaml");

TEST(Security, SecureLockstepRunWritesThePlainTrajectory) {
  const std::string plain = fresh_dir("sec_plain"), secure = fresh_dir("sec_secure");
  const Result a = herd_run(kOpenField, 130, plain);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const Result b = herd_run(kOpenField, 131, secure, {"--secure", "--startup-timeout", "90"});
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const nlohmann::json s = read_json(secure + "/summary.json");
  EXPECT_TRUE(s["secure"].get<bool>());
  // herd run's own participant, with its supervisor identity, heard the world start ticking.
  EXPECT_TRUE(s.contains("cpu_per_tick_ms")) << s.dump(2);
  EXPECT_TRUE(fs::exists(secure + "/keys/sheep-4/permissions.p7s"));  // made into the run directory
  const std::string t = read_file(plain + "/trajectory.csv");
  ASSERT_GT(t.size(), 1000u);
  EXPECT_TRUE(t == read_file(secure + "/trajectory.csv")) << "the secure run's trajectory.csv differs";
}

// An outsider without credentials: it subscribes to every herd topic and, knowing the run id
// (read here from herd run's own output, as a user on the machine could), says hello for every
// agent and sprays commands on every command topic. Without security each hello would take an
// agent's command topic and the run would change; with it nothing matches.
TEST(Security, AParticipantWithoutCredentialsGetsNothingAndChangesNothing) {
  const std::string keys = fresh_dir("sec_outsider_keys");
  make_keys(kOpenField, keys);
  const std::string reference = fresh_dir("sec_outsider_ref"), dir = fresh_dir("sec_outsider");
  const Result ref = herd_run(kOpenField, 132, reference, {"--keys", keys, "--startup-timeout", "90"});
  ASSERT_EQ(ref.exit_code, 0) << ref.output;

  const int domain = 133;
  dds::Node outsider(domain, "outsider");
  Eavesdropper ears(outsider);
  std::vector<dds::Writer<msg::Command>*> forged;
  for (int id = 0; id <= 4; ++id)
    forged.push_back(&outsider.writer<msg::CommandPubSubType>(dds::command_topic(id), outsider.per_tick(dds::kCommandWriter)));
  auto& hello = outsider.writer<msg::HelloPubSubType>(dds::kHelloTopic, dds::kNoticeWriter);

  const std::string log = dir + "/herd.log";
  const pid_t herd = spawn({bin("herd"), "run", "--transport", "udp", kOpenField, "--out", dir, "--domain", std::to_string(domain), "--keys",
                            keys, "--no-plot", "--startup-timeout", "90"},
                           log);
  const std::string run_id = run_id_from_log(log, 30);
  ASSERT_FALSE(run_id.empty()) << read_file(log);
  std::atomic<bool> done{false};
  int matched = 0;
  std::thread spray([&] {
    msg::Command c;
    c.run_id(run_id);
    msg::Vec2 v;
    v.x(1.0);
    v.y(-1.0);
    c.velocity(v);
    msg::Hello h;
    h.run_id(run_id);
    h.protocol_version(msg::HERD_PROTOCOL_VERSION);
    for (std::uint64_t k = 0; !done; ++k) {
      for (int id = 0; id <= 4; ++id) {
        c.agent(id);
        h.agent(id);
        // A refused write is only a sample fewer in the spray: the test counts what the world ignored.
        (void)hello.write(h);
        c.tick(k % 6000);
        (void)forged[id]->write(c);
        matched = std::max(matched, forged[id]->matched().current());
      }
      std::this_thread::sleep_for(10ms);
    }
  });
  const int code = wait_for(herd, 240);
  done = true;
  spray.join();
  ASSERT_EQ(code, 0) << read_file(log);
  EXPECT_EQ(ears.total(), 0) << "the outsider received samples";
  for (const auto& [topic, n] : ears.received()) EXPECT_EQ(n, 0) << topic;
  // Each forged writer matches the outsider's own reader on its topic, and nothing else.
  EXPECT_LE(matched, 1) << "a forged command writer matched a reader of the run";
  EXPECT_LE(hello.matched().current(), 1);
  EXPECT_TRUE(read_file(reference + "/trajectory.csv") == read_file(dir + "/trajectory.csv"))
      << "the outsider changed the trajectory";
  EXPECT_EQ(read_json(dir + "/summary.json")["foreign_commands"].get<int>(), 0);
}

/// Creates a reader (or a writer) and reports how many peers it matched within `wait`; -1 when
/// Fast DDS refused to create it (the local permissions check).
template <class Make>
int matched_or_refused(Make make, std::chrono::milliseconds wait) {
  try {
    const auto& counter = make();
    counter.wait_for(1, wait);
    return counter.current();
  } catch (const dds::DdsError&) {
    return -1;
  }
}

TEST(Security, SheepFoursIdentityReadsOnlyItsOwnObservationAndWritesOnlyItsOwnCommand) {
  const std::string keys = fresh_dir("sec_sheep4_keys"), dir = fresh_dir("sec_sheep4");
  make_keys(kOpenField, keys);
  // Long enough to look around in: realtime, 20 simulated seconds.
  const std::string scenario = dir + "/short.yaml";
  std::string text = read_file(kOpenField);
  text.replace(text.find("max_time: 300"), 13, "max_time: 20");
  write_file(scenario, text);
  const int domain = 139;
  const pid_t herd = spawn({bin("herd"), "run", "--transport", "udp", scenario, "--out", dir + "/run", "--domain", std::to_string(domain),
                            "--keys", keys, "--mode", "realtime", "--no-plot", "--startup-timeout", "90"},
                           dir + "/herd.log");
  // Join once the run is ticking: the probe is a latecomer, as an intruding process would be.
  bool ticking = false;
  for (int i = 0; i < 1800 && !ticking; ++i) {
    ticking = read_file(dir + "/run/events.log").find("all agents present") != std::string::npos;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(ticking) << read_file(dir + "/herd.log");

  dds::NodeOptions as4;
  as4.process = "sheep-4";
  as4.keys = keys;
  dds::Node probe(domain, "herd-probe-sheep-4", as4);
  std::atomic<int> own{0}, stolen{0};
  auto& mine = probe.reader<msg::ObservationPubSubType>(dds::observation_topic(4), probe.per_tick(dds::kObservationReader),
                                                        [&](msg::Observation&, const dds::fdds::SampleInfo&) { ++own; });
  auto observe = [&](int id) {
    return matched_or_refused(
        [&]() -> const dds::MatchCounter& {
          return probe
              .reader<msg::ObservationPubSubType>(dds::observation_topic(id), probe.per_tick(dds::kObservationReader),
                                                  [&](msg::Observation&, const dds::fdds::SampleInfo&) { ++stolen; })
              .matched();
        },
        3s);
  };
  auto command = [&](int id) {
    return matched_or_refused(
        [&]() -> const dds::MatchCounter& {
          return probe.writer<msg::CommandPubSubType>(dds::command_topic(id), probe.per_tick(dds::kCommandWriter))
              .matched();
        },
        3s);
  };
  // The control: with the same identity, its own observation topic matches the world and flows.
  ASSERT_TRUE(mine.matched().wait_for(1, 20s)) << read_file(dir + "/herd.log");
  EXPECT_LE(observe(0), 0) << "sheep 4's identity matched herd/obs/sheepdog";
  EXPECT_LE(observe(1), 0) << "sheep 4's identity matched herd/obs/sheep_1";
  EXPECT_LE(command(0), 0) << "sheep 4's identity matched herd/cmd/sheepdog";
  EXPECT_LE(command(2), 0) << "sheep 4's identity matched herd/cmd/sheep_2";
  for (int i = 0; i < 400 && own == 0; ++i) std::this_thread::sleep_for(50ms);  // ticking starts
  EXPECT_GT(own.load(), 0);
  EXPECT_EQ(stolen.load(), 0);

  // The monitor reads everything (the sheepdog's observation too) and may write nothing.
  dds::NodeOptions as_monitor;
  as_monitor.process = "monitor";
  as_monitor.keys = keys;
  dds::Node monitor(domain, "herd-monitor", as_monitor);
  std::atomic<int> seen{0};
  auto& all = monitor.reader<msg::ObservationPubSubType>(dds::observation_topic(0), monitor.per_tick(dds::kObservationReader),
                                                         [&](msg::Observation&, const dds::fdds::SampleInfo&) { ++seen; });
  EXPECT_TRUE(all.matched().wait_for(1, 10s));
  EXPECT_THROW(monitor.writer<msg::CommandPubSubType>(dds::command_topic(0), monitor.per_tick(dds::kCommandWriter)),
               dds::DdsError);
  for (int i = 0; i < 100 && seen == 0; ++i) std::this_thread::sleep_for(50ms);
  EXPECT_GT(seen.load(), 0);
  EXPECT_EQ(wait_for(herd, 120), 1) << read_file(dir + "/herd.log");  // max_time, as asked
}

// Bad credentials: every process refuses them before DDS starts, with exit 3 and one message
// naming the file.
struct BadKeys {
  const char* name;
  const char* file;  // in the sheep-4 folder
};
void PrintTo(const BadKeys& c, std::ostream* os) { *os << c.name; }
class BadCredentials : public ::testing::TestWithParam<BadKeys> {};

TEST_P(BadCredentials, ExitThreeNamingTheFile) {
  const BadKeys& c = GetParam();
  const std::string keys = fresh_dir(std::string("sec_bad_") + c.name);
  make_keys(kOpenField, keys);
  const dds::Grant sheep4 = dds::run_grants({1, 2, 3, 4})[5];
  ASSERT_EQ(sheep4.name, "sheep-4");
  const std::string folder = keys + "/sheep-4";
  if (std::string(c.name) == "missing") {
    fs::remove(folder + "/key.pem");
  } else if (std::string(c.name) == "other_ca") {
    const std::string other = fresh_dir(std::string("sec_bad_other_") + c.name);
    make_keys(kOpenField, other);
    fs::copy_file(other + "/sheep-4/cert.pem", folder + "/cert.pem", fs::copy_options::overwrite_existing);
    fs::copy_file(other + "/sheep-4/key.pem", folder + "/key.pem", fs::copy_options::overwrite_existing);
  } else if (std::string(c.name) == "expired") {
    dds::issue_identity(keys, sheep4, {-2 * 86400L, -86400L});
  } else {
    // Permissions signed by another permissions CA.
    const std::string other = fresh_dir(std::string("sec_bad_other_") + c.name);
    make_keys(kOpenField, other);
    fs::copy_file(other + "/sheep-4/permissions.p7s", folder + "/permissions.p7s", fs::copy_options::overwrite_existing);
  }
  const std::string file = folder + "/" + c.file;
  for (const auto& argv : std::vector<std::vector<std::string>>{
           {bin("herd-sheep"), "--id", "4", "--keys", keys, "--domain", "134", "--wait", "2"},
           {bin("herd"), "run", "--transport", "udp", kOpenField, "--keys", keys, "--out", keys + "/run", "--domain", "134", "--no-plot"}}) {
    const Result r = run(argv, 30);
    EXPECT_EQ(r.exit_code, 3) << argv[0] << ": " << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << "expected " << file << " in: " << r.output;
  }
  EXPECT_TRUE(find_processes({"herd-world", "134"}).empty());
}

INSTANTIATE_TEST_SUITE_P(Keys, BadCredentials,
                         ::testing::Values(BadKeys{"missing", "key.pem"}, BadKeys{"other_ca", "cert.pem"},
                                           BadKeys{"expired", "cert.pem"},
                                           BadKeys{"other_permissions_ca", "permissions.p7s"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Security, EveryIdentityHasLeastPrivilege) {
  const auto grants = dds::run_grants({1, 2, 3, 4});
  ASSERT_EQ(grants.size(), 8u);  // world, sheepdog, 4 sheep, supervisor, monitor
  for (const dds::Grant& g : grants) {
    if (g.name.rfind("sheep-", 0) != 0) continue;
    const std::string id = g.name.substr(6);
    EXPECT_EQ(g.publish, (std::vector<std::string>{"herd/cmd/sheep_" + id, dds::kHelloTopic})) << g.name;
    EXPECT_EQ(g.subscribe,
              (std::vector<std::string>{dds::kScenarioTopic, dds::kControlTopic, "herd/obs/sheep_" + id}))
        << g.name;
  }
  EXPECT_TRUE(grants.back().publish.empty());  // the monitor
  EXPECT_EQ(grants.back().subscribe.size(), dds::all_topics(4).size());
}

}  // namespace
}  // namespace herd::test
