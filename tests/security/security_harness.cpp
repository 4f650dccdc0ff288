// What the security and run-isolation tests share: runs of open_field, keystores, and
// participants from inside the test that read or write any herd topic.
#include "security_harness.hpp"

#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

namespace herd::test {

Result herd_run(const std::string& scenario, int domain, const std::string& dir, const std::vector<std::string>& extra,
                double timeout_s) {
  std::vector<std::string> argv{bin("herd"), "run", "--transport", "udp", scenario, "--out", dir, "--domain", std::to_string(domain),
                                "--no-plot"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run(argv, timeout_s);
}

void make_keys(const std::string& scenario, const std::string& dir) {
  const Result r = run({bin("herd"), "keys", scenario, "--out", dir}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

std::string run_id_from_log(const std::string& log, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  const std::regex start(R"(, run ([0-9a-f]+))");
  while (std::chrono::steady_clock::now() < deadline) {
    std::smatch m;
    const std::string text = read_file(log);
    if (std::regex_search(text, m, start)) return m[1];
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "";
}

namespace {
template <class PubSub>
void count_on(dds::Node& node, const std::string& topic, const std::string& profile, std::shared_ptr<std::atomic<int>> n) {
  const auto self = node.participant()->guid().guidPrefix;
  node.reader<PubSub>(topic, profile, [n, self](typename PubSub::type&, const dds::fdds::SampleInfo& info) {
    if (info.sample_identity.writer_guid().guidPrefix != self) ++*n;
  });
}
}  // namespace

Eavesdropper::Eavesdropper(dds::Node& node, int sheep) {
  for (const std::string& t : dds::all_topics(sheep)) {
    auto n = std::make_shared<std::atomic<int>>(0);
    counts_[t] = n;
    if (t == dds::kScenarioTopic)
      count_on<msg::ScenarioAnnouncementPubSubType>(node, t, dds::kDurableReader, n);
    else if (t == dds::kControlTopic)
      count_on<msg::RunControlPubSubType>(node, t, dds::kDurableReader, n);
    else if (t == dds::kSheepdogStatusTopic)
      count_on<msg::SheepdogStatusPubSubType>(node, t, dds::kDurableReader, n);
    else if (t == dds::kClockTopic)
      count_on<msg::ClockPubSubType>(node, t, dds::kClockReader, n);
    else if (t == dds::kFaultNoticeTopic)
      count_on<msg::FaultNoticePubSubType>(node, t, dds::kNoticeReader, n);
    else if (t == dds::kHelloTopic)
      count_on<msg::HelloPubSubType>(node, t, dds::kNoticeReader, n);
    else if (t.rfind("herd/obs/", 0) == 0)
      count_on<msg::ObservationPubSubType>(node, t, node.per_tick(dds::kObservationReader), n);
    else
      count_on<msg::CommandPubSubType>(node, t, node.per_tick(dds::kCommandReader), n);
  }
}

std::map<std::string, int> Eavesdropper::received() const {
  std::map<std::string, int> out;
  for (const auto& [t, n] : counts_) out[t] = n->load();
  return out;
}

int Eavesdropper::total() const {
  int total = 0;
  for (const auto& [t, n] : counts_) total += n->load();
  return total;
}

}  // namespace herd::test
